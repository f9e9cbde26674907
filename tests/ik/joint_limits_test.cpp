// JointLimits: off unless an axis is enabled.
#include "marionette/ik/joint_limits.hpp"

#include <gtest/gtest.h>

namespace marionette {
namespace {

TEST(JointLimits, OffByDefault) {
  const JointLimits limits(5);
  EXPECT_EQ(limits.joints.size(), 5u);
  EXPECT_FALSE(limits.any_enabled());
}

TEST(JointLimits, AnyEnabledAxisTurnsThemOn) {
  JointLimits limits(3);
  limits.joints[2][1].enabled = true;
  EXPECT_TRUE(limits.any_enabled());
}

}  // namespace
}  // namespace marionette
