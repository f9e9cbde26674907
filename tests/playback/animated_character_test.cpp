// AnimatedCharacter, the per-frame state the app, `marionette skin` and `bench skin` pose: what drives the pose
// (keys over the clip, overrides over both, the bind pose over everything) and the skin it gives.
#include "marionette/playback/animated_character.hpp"

#include <algorithm>
#include <thread>

#include <gtest/gtest.h>

#include "marionette/character/builtin.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

class Playback : public ::testing::Test {
 protected:
  AnimatedCharacter walker{builtin_character()};
  const int arm = *walker.skeleton().find("LeftArm");
};

TEST_F(Playback, SamplesTheClipAndRunsForwardKinematics) {
  walker.update({0, 0.4, WrapMode::Clamp});
  const Character& c = walker.character();
  Pose pose = rest_pose(c.skeleton);
  ClipPlayer(c.skeleton, c.clips[0]).sample(0.4, WrapMode::Clamp, pose);
  std::vector<Transform> model(c.skeleton.joint_count());
  LocalToModelJob{&c.skeleton, &pose, Transform::Identity(), model}.run();
  for (int j = 0; j < c.skeleton.joint_count(); ++j)
    EXPECT_TRUE(walker.model()[j].isApprox(model[j], 1e-12)) << c.skeleton.joint(j).name;
  // A clip index past the clips is the rest pose.
  walker.update({5, 0.4, WrapMode::Clamp});
  EXPECT_TRUE(walker.pose().rotations[arm].isApprox(rest_pose(c.skeleton).rotations[arm]));
}

TEST_F(Playback, KeysDriveThePoseAndOverridesGoOnTop) {
  KeyedClip keys;
  keys.length = 1.0;
  PoseKey key;
  key.pose = rest_pose(walker.skeleton());
  key.pose.rotations[arm] = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  keys.keys.push_back(key);
  walker.update({0, 0.4, WrapMode::Loop, false, nullptr, &keys});
  EXPECT_TRUE(walker.pose().rotations[arm].isApprox(key.pose.rotations[arm], 1e-12));
  const JointOverrides overrides = {{arm, Eigen::Vector3d(10.0, 20.0, 30.0)}};
  walker.update({0, 0.4, WrapMode::Loop, false, &overrides, &keys});
  EXPECT_TRUE(walker.local_euler_degrees(arm).isApprox(Eigen::Vector3d(10.0, 20.0, 30.0), 1e-9));
}

TEST_F(Playback, TheBindPoseSkinsToTheMeshAsItIs) {
  walker.update({0, 0.4, WrapMode::Loop, true});
  for (const Transform& m : walker.skinning_matrices(0)) EXPECT_TRUE(m.isApprox(Transform::Identity(), 1e-9));
  walker.skin_on_cpu(SkinningMethod::Linear);
  const SkinnedMesh& mesh = walker.meshes()[0];
  for (std::size_t v = 0; v < mesh.vertex_count(); v += 97)
    EXPECT_LT((walker.cpu_positions(0)[v] - mesh.positions[v]).norm(), 1e-3f) << v;
}

TEST_F(Playback, SkinsLikeTheSkinningJob) {
  walker.update({0, 0.7, WrapMode::Loop});
  walker.skin_on_cpu(SkinningMethod::DualQuaternion);
  const SkinnedMesh& mesh = walker.meshes()[0];
  const PackedSkin packed(mesh);
  std::vector<Eigen::Vector3f> positions(mesh.vertex_count()), normals(mesh.vertex_count());
  // As many threads as AnimatedCharacter takes, so that the same vertices share a SIMD batch.
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ASSERT_TRUE(
      (SkinningJob{SkinningMethod::DualQuaternion, walker.skinning_matrices(0), &packed, positions, normals, threads}
           .run()));
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) ASSERT_EQ(walker.cpu_positions(0)[v], positions[v]) << v;
}

}  // namespace
}  // namespace marionette
