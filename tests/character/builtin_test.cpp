#include "marionette/character/builtin.hpp"

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/animation/animation.hpp"
#include "marionette/animation/sampling.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skeleton/normalization.hpp"

namespace marionette {
namespace {

struct Posed {
  std::vector<Transform> joints;
  std::vector<Eigen::Vector3d> tips;
};

Posed pose_at(const Character& c, const Animation& a, double time) {
  Pose pose(c.skeleton.joint_count());
  SamplingJob{&a, time, WrapMode::Loop, &pose}.run();
  Posed out{std::vector<Transform>(c.skeleton.joint_count()), std::vector<Eigen::Vector3d>(c.skeleton.end_sites().size())};
  LocalToModelJob{&c.skeleton, &pose, Transform::Identity(), out.joints}.run();
  end_site_positions(c.skeleton, out.joints, out.tips);
  return out;
}

TEST(Builtin, AHumanoidInCentimetres) {
  const Character c = load_character("builtin:");
  EXPECT_EQ(c.source, "builtin:");
  EXPECT_GE(c.skeleton.joint_count(), 20);
  EXPECT_LE(c.skeleton.joint_count(), 25);
  for (const char* name : {"Hips", "Head", "LeftHand", "RightHand", "LeftFoot", "RightFoot", "LeftForeArm"})
    EXPECT_TRUE(c.skeleton.find(name)) << name;
  const Pose rest = rest_pose(c.skeleton);
  std::vector<Transform> model(c.skeleton.joint_count());
  LocalToModelJob{&c.skeleton, &rest, Transform::Identity(), model}.run();
  const Eigen::AlignedBox3d box = skeleton_bounds(c.skeleton, model);
  EXPECT_NEAR(box.sizes().y(), 174.0, 5.0);  // 1.75 m
  EXPECT_NEAR(box.min().y(), 0.0, 2.0);
  // Arm span about equals height, as in people.
  EXPECT_NEAR(box.sizes().x(), 178.0, 10.0);
}

TEST(Builtin, WalkLoopsSeamlesslyAndMovesTheFeet) {
  const Character c = builtin_character();
  ASSERT_EQ(c.clips.size(), 1u);
  ASSERT_NE(c.clips[0].channels(), nullptr);
  const ChannelClip& walk = *c.clips[0].channels();
  EXPECT_GE(walk.duration(), 2.0);
  EXPECT_LE(walk.duration(), 5.0);
  const auto first = walk.frame(0), last = walk.frame(walk.frame_count - 1);
  for (int i = 0; i < walk.channel_count; ++i) EXPECT_NEAR(first[i], last[i], 1e-9);

  const Animation a(c.skeleton, walk);
  const int left_foot = *c.skeleton.find("LeftFoot");
  double min_z = 1e9, max_z = -1e9, lowest_tip = 1e9;
  for (int f = 0; f < 60; ++f) {
    const Posed p = pose_at(c, a, f * walk.duration() / 60);
    min_z = std::min(min_z, p.joints[left_foot].translation().z());
    max_z = std::max(max_z, p.joints[left_foot].translation().z());
    for (const auto& tip : p.tips) lowest_tip = std::min(lowest_tip, tip.y());
  }
  EXPECT_GT(max_z - min_z, 30.0);  // a stride of several tens of centimetres
  EXPECT_GT(lowest_tip, -5.0);      // feet do not sink far into the ground
  EXPECT_LT(lowest_tip, 8.0);       // and do reach it
}

TEST(Character, UnknownKindsAreBadInput) {
  EXPECT_THROW(load_character("walk.xyz"), InputError);
  EXPECT_THROW(load_character("/no/such/file.bvh"), InputError);
}

}  // namespace
}  // namespace marionette
