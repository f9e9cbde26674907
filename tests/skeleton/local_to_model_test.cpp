#include "marionette/skeleton/local_to_model.hpp"

#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace marionette {
namespace {

using C = Channel;

// A planar arm along +y: shoulder at (0,10,0), elbow 5 above, tip 4 above.
Skeleton arm() {
  Skeleton s;
  s.add_joint({"root", -1, {0, 10, 0}});
  s.add_joint({"elbow", 0, {0, 5, 0}});
  s.add_end_site({1, {0, 4, 0}});
  return s;
}

// The arm's channels, and none for the joints added after it.
ChannelLayout arm_layout(const Skeleton& s) {
  ChannelLayout layout({{C::Xposition, C::Yposition, C::Zposition, C::Zrotation}, {C::Zrotation}});
  while (layout.joint_count() < s.joint_count()) layout.add_joint({});
  return layout;
}

std::vector<Transform> fk(const Skeleton& s, const std::vector<double>& row, Transform root = Transform::Identity()) {
  Pose pose(s.joint_count());
  pose_from_channels(s, arm_layout(s), row, pose);
  std::vector<Transform> model(s.joint_count());
  EXPECT_TRUE((LocalToModelJob{&s, &pose, root, model}.run()));
  return model;
}

TEST(LocalToModel, MatchesAPoseComputedByHand) {
  const Skeleton s = arm();
  // Root at (1,2,3) turned 90 degrees about z: its +y points to -x. Elbow turned another 90: +y points to -y.
  const auto model = fk(s, {1, 2, 3, 90, 90});
  EXPECT_TRUE(model[0].translation().isApprox(Eigen::Vector3d(1, 2, 3), 1e-12));
  EXPECT_TRUE(model[1].translation().isApprox(Eigen::Vector3d(1 - 5, 2, 3), 1e-12));
  std::vector<Eigen::Vector3d> tip(1);
  end_site_positions(s, model, tip);
  EXPECT_TRUE(tip[0].isApprox(Eigen::Vector3d(-4, 2 - 4, 3), 1e-12));
  // Each joint's frame: the elbow's x axis points to -x after 180 degrees about z.
  EXPECT_TRUE((model[1].linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitX(), 1e-12));
}

TEST(LocalToModel, IsTheProductOfLocalFramesFromTheRoot) {
  const Skeleton s = arm();
  const std::vector<double> row = {0.5, -2, 7, 33, -71};
  Pose pose(s.joint_count());
  pose_from_channels(s, arm_layout(s), row, pose);
  const auto model = fk(s, row);
  auto local = [&](int j) {
    Transform t = Transform::Identity();
    t.linear() = pose.rotations[j].toRotationMatrix();
    t.translation() = pose.translations[j];
    return t;
  };
  EXPECT_TRUE(model[1].isApprox(local(0) * local(1), 1e-12));
}

TEST(LocalToModel, RootTransformAppliesAboveEveryRoot) {
  Skeleton s = arm();
  s.add_joint({"second_root", -1, {5, 0, 0}});
  Transform scale = Transform::Identity();
  scale.linear() *= 0.01;
  scale.translation() = Eigen::Vector3d(1, 0, 0);
  const auto plain = fk(s, {0, 10, 0, 0, 0});
  const auto scaled = fk(s, {0, 10, 0, 0, 0}, scale);
  for (int j = 0; j < s.joint_count(); ++j)
    EXPECT_TRUE(scaled[j].translation().isApprox(scale * plain[j].translation(), 1e-12));
}

TEST(LocalToModel, ValidateRejectsMismatchedBuffers) {
  const Skeleton s = arm();
  Pose pose(s.joint_count());
  std::vector<Transform> too_small(1);
  EXPECT_FALSE((LocalToModelJob{&s, &pose, Transform::Identity(), too_small}.run()));
  EXPECT_FALSE((LocalToModelJob{nullptr, &pose, Transform::Identity(), too_small}.validate()));
}

TEST(LocalToModel, DeepChainIsIterative) {
  Skeleton s;
  constexpr int kDepth = 100000;
  for (int i = 0; i < kDepth; ++i) s.add_joint({"j" + std::to_string(i), i - 1, {0, 1, 0}});
  const Pose pose = rest_pose(s);
  std::vector<Transform> model(kDepth);
  ASSERT_TRUE((LocalToModelJob{&s, &pose, Transform::Identity(), model}.run()));
  EXPECT_DOUBLE_EQ(model.back().translation().y(), kDepth);
}

}  // namespace
}  // namespace marionette
