#pragma once
// Per-joint limits on the Euler angles inverse kinematics may give a joint, in the joint's editing_order
// (channel_layout.hpp). Off by default; io/joint_limits_file.hpp stores them as JSON.
#include <array>
#include <vector>

#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

struct AxisLimit {
  bool enabled = false;
  double min_degrees = -180.0;
  double max_degrees = 180.0;
};

// One entry per skeleton joint; axis k is the k-th axis of the joint's editing order.
struct JointLimits {
  std::vector<std::array<AxisLimit, 3>> joints;

  JointLimits() = default;
  explicit JointLimits(int joint_count) : joints(static_cast<std::size_t>(joint_count)) {}
  bool any_enabled() const;
};

}  // namespace marionette
