#include "marionette/skeleton/normalization.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

Eigen::AlignedBox3d box(Eigen::Vector3d lo, Eigen::Vector3d hi) { return {lo, hi}; }

TEST(Normalization, PowerOfTenScaleCentredOnXZWithFeetOnTheGround) {
  const auto b = box({-20, 3, 10}, {40, 173, 30});  // longest side 170 (cm)
  const Transform n = normalization_transform(b);
  EXPECT_DOUBLE_EQ(n.linear()(0, 0), 0.01);
  const Eigen::Vector3d lo = n * b.min(), hi = n * b.max();
  EXPECT_NEAR(lo.y(), 0.0, 1e-15);
  EXPECT_NEAR(lo.x() + hi.x(), 0.0, 1e-15);
  EXPECT_NEAR(lo.z() + hi.z(), 0.0, 1e-15);
  EXPECT_NEAR(hi.y(), 1.7, 1e-12);
}

TEST(Normalization, LongestSideLandsInOneToTen) {
  for (double side : {0.001, 0.5, 1.0, 9.99, 10.0, 25.65, 100.0, 173.0, 1000.0, 12345.0}) {
    const Transform n = normalization_transform(box({0, 0, 0}, {side, side / 3, side / 2}));
    const double scaled = side * n.linear()(0, 0);
    EXPECT_GE(scaled, 1.0) << side;
    EXPECT_LT(scaled, 10.0) << side;
  }
}

TEST(Normalization, DegenerateBoxesStayFinite) {
  const Transform point = normalization_transform(box({1, 2, 3}, {1, 2, 3}));
  EXPECT_DOUBLE_EQ(point.linear()(0, 0), 1.0);
  EXPECT_TRUE(point.translation().allFinite());
  EXPECT_TRUE(normalization_transform(Eigen::AlignedBox3d()).isApprox(Transform::Identity()));
}

TEST(Normalization, BoundsIncludeEndSites) {
  Skeleton s;
  s.add_joint({"root", -1, {0, 0, 0}});
  s.add_end_site({0, {0, 50, 0}});
  const Pose pose = rest_pose(s);
  std::vector<Transform> model(1);
  LocalToModelJob{&s, &pose, Transform::Identity(), model}.run();
  EXPECT_DOUBLE_EQ(skeleton_bounds(s, model).max().y(), 50.0);
}

}  // namespace
}  // namespace marionette
