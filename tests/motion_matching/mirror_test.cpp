// Mirror images: every joint at the reflection of its partner, twice mirrored is the pose itself.
#include <gtest/gtest.h>

#include "bandai.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/motion_matching/mirror.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

void expect_mirrored(const Skeleton& skeleton, const Clip& clip, double tolerance) {
  const Pose reference = find_humanoid_reference(skeleton, &clip, std::nullopt).pose;
  const HumanoidMap map = detect_humanoid_map(skeleton, reference).map;
  const ClipPlayer player(skeleton, clip);
  std::vector<Pose> poses;
  for (double t = 0.0; t < clip.duration(); t += 0.1) {
    poses.emplace_back(skeleton.joint_count());
    player.sample(t, WrapMode::Clamp, poses.back());
    poses.back().scales.clear();
  }
  const std::span<const Pose> all(poses);
  const MirrorRig rig = build_mirror_rig(skeleton, map, std::span(&all, 1));
  for (int r = 0; r < kHumanoidRoleCount; ++r) {
    const auto role = static_cast<HumanoidRole>(r);
    if (humanoid_role_name(role).starts_with("left_") && map.has(role)) {
      EXPECT_EQ(rig.partner[map.joint(role)], map.joint(sided(role, BodySide::Right))) << humanoid_role_name(role);
    }
  }
  const int n = skeleton.joint_count();
  std::vector<Transform> model(n), mirrored_model(n);
  Pose mirrored, twice;
  for (const Pose& pose : poses) {
    mirror_pose(rig, pose, mirrored);
    mirror_pose(rig, mirrored, twice);
    LocalToModelJob{&skeleton, &pose, Transform::Identity(), model}.run();
    LocalToModelJob{&skeleton, &mirrored, Transform::Identity(), mirrored_model}.run();
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d reflected = rig.world * model[rig.partner[j]].translation();
      ASSERT_LT((mirrored_model[j].translation() - reflected).norm(), tolerance) << skeleton.joint(j).name;
      ASSERT_LT(twice.rotations[j].angularDistance(pose.rotations[j]), 1e-9);
      ASSERT_LT((twice.translations[j] - pose.translations[j]).norm(), 1e-9);
    }
  }
}

TEST(Mirror, BuiltinWalk) {
  const Character c = builtin_character();
  expect_mirrored(c.skeleton, c.clips.front(), 1e-9);
}

TEST(Mirror, BandaiWalkWhoseLeftAndRightFramesDiffer) {
  // Bandai's rest pose lays every bone along x, so the sides' joint frames are not mirror images of each other.
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::BandaiClips bandai = testing::load_bandai({"bandai-locomotion/dataset-2_walk_normal_001.bvh"});
  // Left and right bone lengths differ by up to 0.04 cm in the file: positions mirror to within that.
  expect_mirrored(bandai.characters[0].skeleton, bandai.characters[0].clips.front(), 0.2);
}

}  // namespace
}  // namespace marionette
