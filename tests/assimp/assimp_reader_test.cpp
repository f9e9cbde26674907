// FBX and COLLADA through read_assimp on the shared files. The counts were found outside this code: joints are
// `assimp info`'s node count (Debian's assimp-utils 5.2.5) less its "$AssimpFbx$" pivot helpers, which
// read_assimp folds; vertices, triangles, clips, ticks and durations are from `assimp dump FILE -tri -jiv`
// (triangulate, join identical vertices: read_assimp's steps); the most influences per vertex from the
// aiBone weights of that dump. Transforms, animation and skinning are checked against assimp's own scene
// (assimp_oracle.hpp).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "assimp_oracle.hpp"
#include "marionette/animation/clip.hpp"
#include "marionette/assimp/assimp_reader.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "support/posed_skin.hpp"
#include "support/shared_data.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

struct Expected {
  std::string file;  // under skinned/other/
  int joints;
  std::vector<std::size_t> mesh_vertices;  // per mesh
  std::size_t triangles;                   // all meshes
  int max_influences;                      // over all meshes; 0 without meshes
  std::string clip;                        // the one clip's name, or empty for none
  double duration;                         // seconds
};

const std::vector<Expected>& expected_files() {
  static const std::vector<Expected> files = {
      {"ozz_pab/arnaud.fbx", 56, {3748}, 6670, 5, "", 0.0},
      {"ozz_pab/walk.fbx", 77, {}, 0, 0, "walk", 40.0 / 30.0},
      {"assimp_fbx/animation_with_skeleton.fbx", 21, {2464}, 2112, 6, "Armature|ArmatureAction", 20.0 / 24.0},
      {"assimp_fbx/huesitos.fbx", 16, {128}, 120, 4, "Armature|Action", 39.0 / 25.0},
      {"Geno/Geno.fbx", 77, {10329}, 18660, 6, "", 0.0},
      {"collada/seymour.dae", 79, {663, 28, 2071, 821}, 990 + 24 + 2749 + 1118, 5, "animation", 12.5},
      {"collada/astro_maya.dae", 69, {663, 28, 2073, 826}, 990 + 24 + 2749 + 1118, 4, "animation", 1.08333},
  };
  return files;
}

std::filesystem::path path_of(const std::string& file) { return testing::shared_data("skinned/other/" + file); }

// Largest entry of |a - b| over the 3x4 part, relative to the scene's size.
double difference(const Eigen::Matrix4d& a, const Transform& b, double size) {
  return (a.topRows<3>() - b.matrix()).cwiseAbs().maxCoeff() / size;
}

// The scene's extent, for relative tolerances: the largest joint translation at rest (at least 1).
double scene_size(const std::vector<Eigen::Matrix4d>& world) {
  double size = 1.0;
  for (const Eigen::Matrix4d& m : world) size = std::max(size, m.topRightCorner<3, 1>().cwiseAbs().maxCoeff());
  return size;
}

std::vector<Transform> model_transforms(const Skeleton& s, const Pose& pose) {
  std::vector<Transform> model(s.joint_count());
  LocalToModelJob{&s, &pose, Transform::Identity(), model}.run();
  return model;
}

// Our meshes in the order read_assimp documents: nodes depth first, each node's meshes, a skin once.
std::vector<std::pair<const aiMesh*, int>> meshes_in_order(const aiScene& scene) {
  std::vector<const aiNode*> nodes;
  testing::collect_nodes(scene.mRootNode, nodes);
  std::vector<std::pair<const aiMesh*, int>> out;
  std::vector<bool> seen(scene.mNumMeshes, false);
  for (int n = 0; n < static_cast<int>(nodes.size()); ++n)
    for (unsigned k = 0; k < nodes[n]->mNumMeshes; ++k) {
      const unsigned m = nodes[n]->mMeshes[k];
      if (scene.mMeshes[m]->HasBones() && seen[m]) continue;
      seen[m] = true;
      out.emplace_back(scene.mMeshes[m], n);
    }
  return out;
}

class AssimpFile : public ::testing::TestWithParam<Expected> {
 protected:
  void SetUp() override {
    MARIONETTE_REQUIRE_SHARED_DATA();
    scene_ = read_assimp(path_of(GetParam().file));
    oracle_ = testing::import_as_documented(importer_, path_of(GetParam().file));
    ASSERT_NE(oracle_, nullptr) << importer_.GetErrorString();
  }
  AssimpScene scene_;
  Assimp::Importer importer_;
  const aiScene* oracle_ = nullptr;
};

TEST_P(AssimpFile, HasTheCounts) {
  const Expected& e = GetParam();
  EXPECT_EQ(scene_.skeleton.joint_count(), e.joints);
  std::vector<std::size_t> vertices;
  std::size_t triangles = 0;
  int influences = 0;
  for (const SkinnedMesh& m : scene_.meshes) {
    vertices.push_back(m.vertex_count());
    triangles += m.triangles.size();
    influences = std::max(influences, m.influences_per_vertex);
    EXPECT_EQ(m.joint_count(), static_cast<std::size_t>(e.joints));
    EXPECT_EQ(m.normals.size(), m.vertex_count());
    EXPECT_EQ(m.uvs.size(), m.vertex_count());
  }
  EXPECT_EQ(vertices, e.mesh_vertices);
  EXPECT_EQ(triangles, e.triangles);
  EXPECT_EQ(influences, e.max_influences);
  ASSERT_EQ(scene_.clips.size(), e.clip.empty() ? 0u : 1u);
  if (!e.clip.empty()) {
    EXPECT_EQ(scene_.clips[0].name, e.clip);
    EXPECT_NEAR(scene_.clips[0].duration, e.duration, 1e-5);
  }
  // The same counts from assimp's own scene, imported as read_assimp documents.
  std::vector<std::size_t> their_vertices;
  std::size_t their_triangles = 0;
  for (const auto& [mesh, node] : meshes_in_order(*oracle_)) {
    their_vertices.push_back(mesh->mNumVertices);
    their_triangles += mesh->mNumFaces;
  }
  EXPECT_EQ(vertices, their_vertices);
  EXPECT_EQ(triangles, their_triangles);
  ASSERT_EQ(scene_.clips.size(), oracle_->mNumAnimations);
  if (!scene_.clips.empty()) {
    EXPECT_EQ(scene_.clips[0].name, oracle_->mAnimations[0]->mName.C_Str());
  }
  // Every FBX here says 1 cm per unit; COLLADA has no such setting.
  if (e.file.ends_with(".fbx"))
    EXPECT_EQ(scene_.unit_scale_factor, 1.0);
  else
    EXPECT_FALSE(scene_.unit_scale_factor.has_value());
}

TEST_P(AssimpFile, NamesEveryNodeInDepthFirstOrder) {
  std::vector<const aiNode*> nodes;
  testing::collect_nodes(oracle_->mRootNode, nodes);
  ASSERT_EQ(static_cast<int>(nodes.size()), scene_.skeleton.joint_count());
  for (int j = 0; j < scene_.skeleton.joint_count(); ++j) {
    const Joint& joint = scene_.skeleton.joint(j);
    EXPECT_EQ(joint.name, nodes[j]->mName.C_Str());
    EXPECT_EQ(joint.name.find("$AssimpFbx$"), std::string::npos) << joint.name;
    const std::string parent = joint.parent < 0 ? "" : scene_.skeleton.joint(joint.parent).name;
    EXPECT_EQ(parent, nodes[j]->mParent ? nodes[j]->mParent->mName.C_Str() : "") << joint.name;
  }
}

TEST_P(AssimpFile, RestTransformsAreTheNodeTransforms) {
  const std::vector<Eigen::Matrix4d> world = testing::node_world(*oracle_, nullptr, 0.0);
  const std::vector<Transform> model = model_transforms(scene_.skeleton, rest_pose(scene_.skeleton));
  const double size = scene_size(world);
  for (int j = 0; j < scene_.skeleton.joint_count(); ++j)
    EXPECT_LT(difference(world[j], model[j], size), 1e-5) << scene_.skeleton.joint(j).name;
}

TEST_P(AssimpFile, ClipsPlayAsAssimpsKeys) {
  if (scene_.clips.empty()) GTEST_SKIP() << "no animation";
  const aiAnimation& anim = *oracle_->mAnimations[0];
  const double tps = anim.mTicksPerSecond;
  const double size = scene_size(testing::node_world(*oracle_, nullptr, 0.0));
  const Clip clip{scene_.clips[0]};
  const ClipPlayer player(scene_.skeleton, clip);
  Pose pose(scene_.skeleton.joint_count());
  // The start, keys and points between them, the end.
  for (const double fraction : {0.0, 0.13, 0.5, 0.77, 1.0}) {
    const double seconds = fraction * clip.duration();
    ASSERT_TRUE(player.sample(seconds, WrapMode::Clamp, pose));
    const std::vector<Transform> model = model_transforms(scene_.skeleton, pose);
    const std::vector<Eigen::Matrix4d> world = testing::node_world(*oracle_, &anim, seconds * tps);
    for (int j = 0; j < scene_.skeleton.joint_count(); ++j)
      EXPECT_LT(difference(world[j], model[j], size), 1e-4) << scene_.skeleton.joint(j).name << " at " << seconds;
  }
}

TEST_P(AssimpFile, SkinsAsAssimpsBones) {
  const auto meshes = meshes_in_order(*oracle_);
  ASSERT_EQ(meshes.size(), scene_.meshes.size());
  const aiAnimation* anim = oracle_->mNumAnimations > 0 ? oracle_->mAnimations[0] : nullptr;
  const double size = scene_size(testing::node_world(*oracle_, nullptr, 0.0));
  // At rest, and halfway through the clip where there is one.
  for (const double fraction : {-1.0, 0.5}) {
    Pose pose = rest_pose(scene_.skeleton);
    double tick = 0.0;
    if (fraction >= 0.0) {
      if (scene_.clips.empty()) continue;
      const Clip clip{scene_.clips[0]};
      ClipPlayer(scene_.skeleton, clip).sample(fraction * clip.duration(), WrapMode::Clamp, pose);
      tick = fraction * clip.duration() * anim->mTicksPerSecond;
    }
    const std::vector<Eigen::Matrix4d> world = testing::node_world(*oracle_, fraction >= 0.0 ? anim : nullptr, tick);
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      const std::vector<Eigen::Vector3d> expected =
          testing::skin_mesh(*oracle_, *meshes[m].first, world, world[meshes[m].second]);
      const std::vector<Eigen::Vector3d> ours = testing::posed_skin(scene_.skeleton, pose, scene_.meshes[m]);
      ASSERT_EQ(ours.size(), expected.size());
      double worst = 0.0;
      for (std::size_t v = 0; v < ours.size(); ++v) worst = std::max(worst, (ours[v] - expected[v]).norm() / size);
      EXPECT_LT(worst, 1e-4) << "mesh " << m << (fraction < 0.0 ? " at rest" : " mid-clip");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SharedData, AssimpFile, ::testing::ValuesIn(expected_files()),
                         [](const ::testing::TestParamInfo<Expected>& p) {
                           std::string name = std::filesystem::path(p.param.file).stem().string();
                           std::replace_if(
                               name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
                           return name;
                         });

TEST(AssimpReader, RenormalisesWeightsWithAWarning) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  // Geno's clusters do not sum to 1 (vertex 0: 0.4477 on Head alone).
  const AssimpScene geno = read_assimp(path_of("Geno/Geno.fbx"));
  ASSERT_EQ(geno.warnings.size(), 1u);
  EXPECT_EQ(geno.warnings[0].rfind(path_of("Geno/Geno.fbx").string() + ": mesh \"Geno\": warning: ", 0), 0u)
      << geno.warnings[0];
  EXPECT_NE(geno.warnings[0].find("renormalised"), std::string::npos);
  EXPECT_EQ(geno.meshes[0].vertex_weights(0)[0], 1.0f);
}

TEST(AssimpReader, AMeshWithoutBonesFollowsItsNode) {
  // OBJ through assimp: no bones at all, and a line that no triangle list can hold.
  const std::filesystem::path obj = std::filesystem::path(::testing::TempDir()) / "rigid.obj";
  std::ofstream(obj) << "o plate\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 3\n";
  const AssimpScene scene = read_assimp(obj);
  ASSERT_EQ(scene.meshes.size(), 1u);
  const SkinnedMesh& m = scene.meshes[0];
  EXPECT_EQ(m.triangles.size(), 1u);
  ASSERT_EQ(m.influences_per_vertex, 1);
  const std::optional<int> node = scene.skeleton.find("plate");
  ASSERT_TRUE(node.has_value());
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    EXPECT_EQ(m.vertex_joints(v)[0], *node);
    EXPECT_EQ(m.vertex_weights(v)[0], 1.0f);
  }
  EXPECT_TRUE(m.inverse_bind[*node].isApprox(Transform::Identity()));
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_EQ(scene.warnings[0], obj.string() + ": warning: mesh \"plate\": left out 1 faces that are points or lines");
}

TEST(AssimpReader, ExtensionsItReads) {
  EXPECT_TRUE(is_assimp_extension(".fbx"));
  EXPECT_TRUE(is_assimp_extension(".dae"));
  EXPECT_FALSE(is_assimp_extension(".FBX"));  // callers lower-case first
  EXPECT_FALSE(is_assimp_extension(".gltf"));
  EXPECT_FALSE(is_assimp_extension(".bvh"));
}

TEST(AssimpReader, AMissingFileIsAnInputError) {
  const std::filesystem::path missing = std::filesystem::path(::testing::TempDir()) / "no_such_file.fbx";
  EXPECT_EQ(testing::input_error_of([&] { read_assimp(missing); }),
            missing.string() + ": cannot open: No such file or directory");
}

TEST(AssimpReader, AssimpsErrorsAreInputErrors) {
  const std::filesystem::path junk = std::filesystem::path(::testing::TempDir()) / "junk.fbx";
  std::ofstream(junk) << "Kaydara FBX Binary  \0 this is not really FBX";
  const std::string what = testing::input_error_of([&] { read_assimp(junk); });
  EXPECT_EQ(what.rfind(junk.string() + ": expected an FBX file that assimp can import, found the error \"", 0), 0u)
      << what;
}

}  // namespace
}  // namespace marionette
