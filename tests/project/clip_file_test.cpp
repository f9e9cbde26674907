// Clips from one file on the character of another, by joint name on one rig: walk.fbx (animation only, the 77
// nodes of the ProAnimationBank rig) on arnaud.fbx (the skinned 56), and the LAFAN1-resolved BVH files on
// Geno.fbx, the mesh of their skeleton; through the humanoid maps where the skeletons differ.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/animation/clip.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/character/character.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/project/clip_file.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "support/posed_skin.hpp"
#include "support/shared_data.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

std::string shared(const std::string& relative) { return testing::shared_data(relative).string(); }

std::vector<Transform> model_of(const Skeleton& s, const Pose& pose) {
  std::vector<Transform> model(s.joint_count());
  LocalToModelJob{&s, &pose, Transform::Identity(), model}.run();
  return model;
}

std::vector<Transform> model_at(const Skeleton& s, const Clip& clip, double time) {
  Pose pose(s.joint_count());
  ClipPlayer(s, clip).sample(time, WrapMode::Clamp, pose);
  return model_of(s, pose);
}

TEST(ClipFile, WalkPlaysOnArnaud) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  Character arnaud = load_character(shared("skinned/other/ozz_pab/arnaud.fbx"));
  ASSERT_TRUE(arnaud.clips.empty());
  ASSERT_EQ(load_clip_onto(arnaud, shared("skinned/other/ozz_pab/walk.fbx")), 1);
  ASSERT_EQ(arnaud.clips.size(), 1u);
  EXPECT_EQ(arnaud.clips[0].name(), "walk");
  EXPECT_NEAR(arnaud.clips[0].duration(), 40.0 / 30.0, 1e-12);
  // Only the mesh's own node is not in walk.fbx.
  ASSERT_EQ(arnaud.warnings.size(), 1u);
  EXPECT_EQ(arnaud.warnings[0], shared("skinned/other/ozz_pab/walk.fbx") + ": warning: 1 of the 56 joints of " +
                                    shared("skinned/other/ozz_pab/arnaud.fbx") +
                                    " have no joint of their name here; they keep their rest transform");

  // Every joint of arnaud is where walk.fbx puts the joint of its name: the tracks and every ancestor match.
  const Character walk = load_character(shared("skinned/other/ozz_pab/walk.fbx"));
  for (const double t : {0.0, 0.4, 0.9, 4.0 / 3.0}) {
    const std::vector<Transform> ours = model_at(arnaud.skeleton, arnaud.clips[0], t);
    const std::vector<Transform> theirs = model_at(walk.skeleton, walk.clips[0], t);
    for (int j = 0; j < arnaud.skeleton.joint_count(); ++j) {
      const std::optional<int> w = walk.skeleton.find(arnaud.skeleton.joint(j).name);
      if (!w) continue;
      EXPECT_LT((ours[j].matrix() - theirs[*w].matrix()).cwiseAbs().maxCoeff(), 1e-9)
          << arnaud.skeleton.joint(j).name << " at " << t;
    }
  }
}

TEST(ClipFile, TheWalkingMeshStaysAPersonOnTheGround) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  Character arnaud = load_character(shared("skinned/other/ozz_pab/arnaud.fbx"));
  load_clip_onto(arnaud, shared("skinned/other/ozz_pab/walk.fbx"));
  ASSERT_EQ(arnaud.meshes.size(), 1u);
  Pose pose(arnaud.skeleton.joint_count());
  const ClipPlayer player(arnaud.skeleton, arnaud.clips[0]);
  double start_z = 0.0;
  for (int i = 0; i <= 8; ++i) {
    player.sample(i * arnaud.clips[0].duration() / 8, WrapMode::Clamp, pose);
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& p : testing::posed_skin(arnaud.skeleton, pose, arnaud.meshes[0])) box.extend(p);
    // 1.8 m tall in centimetres, feet on the floor, arms down (the rest pose is a 1.73 m wide T), walking +z.
    EXPECT_NEAR(box.max().y(), 178, 3) << i;
    EXPECT_NEAR(box.min().y(), 0, 1.5) << i;
    EXPECT_LT(box.sizes().x(), 75) << i;
    if (i == 0) start_z = box.center().z();
    if (i == 8) {
      EXPECT_NEAR(box.center().z() - start_z, 142, 10);  // about 1.07 m/s over 1.33 s
    }
  }
}

TEST(ClipFile, GenoBvhSkeletonIsGenoFbxSkeleton) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const Character fbx = load_character(shared("skinned/other/Geno/Geno.fbx"));
  for (const char* file : {"bvh/lafan1/Geno_stance.bvh", "bvh/lafan1/Geno_bind.bvh"}) {
    const BvhFile bvh = read_bvh(testing::shared_data(file));
    ASSERT_EQ(bvh.skeleton.joint_count(), 75) << file;
    for (int j = 0; j < bvh.skeleton.joint_count(); ++j) {
      const Joint& joint = bvh.skeleton.joint(j);
      const std::optional<int> f = fbx.skeleton.find(joint.name);
      ASSERT_TRUE(f.has_value()) << joint.name << " of " << file;
      const Joint& twin = fbx.skeleton.joint(*f);
      // The BVH root sits under the FBX scene root; every other joint has the parent of its name.
      EXPECT_EQ(joint.parent < 0 ? "RootNode" : bvh.skeleton.joint(joint.parent).name,
                fbx.skeleton.joint(twin.parent).name)
          << joint.name;
      // Geno_bind places the root off the origin (0.0136, 85.529, -2.137 against 0, 85.529, 0).
      if (joint.parent >= 0 || std::string(file).ends_with("stance.bvh")) {
        EXPECT_LT((joint.offset - twin.offset).norm(), 1e-4) << joint.name << " of " << file;
      }
    }
  }
}

TEST(ClipFile, GenoBindMotionPutsTheMeshInItsBindPose) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  Character geno = load_character(shared("skinned/other/Geno/Geno.fbx"));
  ASSERT_EQ(load_clip_onto(geno, shared("bvh/lafan1/Geno_bind.bvh")), 1);
  ASSERT_EQ(geno.meshes.size(), 1u);
  const SkinnedMesh& mesh = geno.meshes[0];
  // The mesh node "Geno" stands at (0, 141.75, -0.05), scaled 1.0319: FBX skins a mesh where its node put it
  // at bind time. Frame 0 of Geno_bind.bvh is that bind pose: every bone's skinning matrix T_i B_i^-1 is the
  // mesh node's transform, so the skinned mesh is the file's mesh in place.
  const Transform mesh_node = model_of(geno.skeleton, rest_pose(geno.skeleton))[*geno.skeleton.find("Geno")];
  EXPECT_NEAR(mesh_node.linear()(0, 0), 1.0319, 1e-4);
  const std::vector<Transform> model = model_at(geno.skeleton, geno.clips[0], 0.0);
  const BvhFile bvh = read_bvh(testing::shared_data("bvh/lafan1/Geno_bind.bvh"));
  for (int b = 0; b < bvh.skeleton.joint_count(); ++b) {
    const int j = *geno.skeleton.find(bvh.skeleton.joint(b).name);
    const Transform m = model[j] * mesh.inverse_bind[j];
    EXPECT_LT((m.matrix() - mesh_node.matrix()).cwiseAbs().maxCoeff(), 1e-3) << geno.skeleton.joint(j).name;
  }
}

// Another skeleton's clips go on through the humanoid maps; a file without clips, or a skeleton with no name in
// common that is no humanoid, is refused, and nothing is appended.
TEST(ClipFile, NeedsClipsAndCommonNamesOrTwoHumanoids) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  Character geno = load_character(shared("skinned/other/Geno/Geno.fbx"));
  EXPECT_EQ(testing::input_error_of([&] { load_clip_onto(geno, shared("skinned/other/ozz_pab/arnaud.fbx")); }),
            shared("skinned/other/ozz_pab/arnaud.fbx") + ": expected a file with clips, found none");
  const std::string fox = shared("skinned/gltf/Fox/Fox.glb");
  EXPECT_EQ(testing::input_error_of([&] { load_clip_onto(geno, fox); })
                .find(fox + ": expected a humanoid skeleton, found no left_upper_leg, left_lower_leg, right_upper_leg, "
                            "right_lower_leg"),
            0u);
  EXPECT_TRUE(geno.clips.empty());

  // Seymour shares no joint name with Geno, but both are humanoids.
  const std::string seymour = shared("skinned/other/collada/seymour.dae");
  ASSERT_EQ(testing::input_error_of([&] { load_clip_onto(geno, seymour); }), testing::kNoError);
  ASSERT_FALSE(geno.clips.empty());
  EXPECT_NE(geno.warnings.back().find(seymour + ": retargeted onto " + geno.source + " through the humanoid maps"),
            std::string::npos)
      << geno.warnings.back();
  // A clip of Geno's skeleton: one track per joint, and it plays there.
  ASSERT_NE(geno.clips.front().tracks(), nullptr);
  EXPECT_EQ(geno.clips.front().tracks()->joints.size(), static_cast<std::size_t>(geno.skeleton.joint_count()));
  Pose pose(geno.skeleton.joint_count());
  EXPECT_TRUE(ClipPlayer(geno.skeleton, geno.clips.front()).sample(0.5, WrapMode::Clamp, pose));
}

}  // namespace
}  // namespace marionette
