// read_gltf against assimp's glTF 2 importer, an independent reading of the same files: joint world matrices
// at t = 0 (assimp's first keys, or its node transforms without a clip) and the skinned rest pose against
// assimp's bind-pose mesh (its vertices through their node's world transform).
#include <map>
#include <string>
#include <vector>

#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <assimp/Importer.hpp>

#include "marionette/animation/clip.hpp"
#include "marionette/gltf/gltf_reader.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skinning/reference_skinning.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out(r, c) = m[r][c];
  return out;
}

// The local transform of `node` at t = 0: its first keys in `animation` where it has a channel.
Eigen::Matrix4d local_at_start(const aiNode* node, const aiAnimation* animation) {
  Eigen::Matrix4d local = to_eigen(node->mTransformation);
  if (animation == nullptr) return local;
  for (unsigned c = 0; c < animation->mNumChannels; ++c) {
    const aiNodeAnim* channel = animation->mChannels[c];
    if (channel->mNodeName != node->mName) continue;
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    if (channel->mNumPositionKeys > 0) {
      const aiVector3D& p = channel->mPositionKeys[0].mValue;
      t.translate(Eigen::Vector3d(p.x, p.y, p.z));
    }
    if (channel->mNumRotationKeys > 0) {
      const aiQuaternion& q = channel->mRotationKeys[0].mValue;
      t.rotate(Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized());
    }
    if (channel->mNumScalingKeys > 0) {
      const aiVector3D& s = channel->mScalingKeys[0].mValue;
      t.scale(Eigen::Vector3d(s.x, s.y, s.z));
    }
    local = t.matrix();
  }
  return local;
}

// World matrix of every named assimp node at t = 0.
void world_at_start(const aiNode* node, const aiAnimation* animation, const Eigen::Matrix4d& parent,
                    std::multimap<std::string, Eigen::Matrix4d>& out) {
  const Eigen::Matrix4d world = parent * local_at_start(node, animation);
  out.emplace(node->mName.C_Str(), world);
  for (unsigned i = 0; i < node->mNumChildren; ++i) world_at_start(node->mChildren[i], animation, world, out);
}

const aiNode* node_with_mesh(const aiNode* node, unsigned mesh, Eigen::Matrix4d& world, const Eigen::Matrix4d& parent) {
  const Eigen::Matrix4d here = parent * to_eigen(node->mTransformation);
  for (unsigned i = 0; i < node->mNumMeshes; ++i)
    if (node->mMeshes[i] == mesh) {
      world = here;
      return node;
    }
  for (unsigned i = 0; i < node->mNumChildren; ++i)
    if (const aiNode* found = node_with_mesh(node->mChildren[i], mesh, world, here)) return found;
  return nullptr;
}

std::vector<Transform> our_world_at_start(const GltfFile& f) {
  Pose pose = rest_pose(f.skeleton);
  if (!f.clips.empty()) {
    const Clip clip{f.clips[0]};
    ClipPlayer(f.skeleton, clip).sample(0.0, WrapMode::Clamp, pose);
  }
  std::vector<Transform> model(f.skeleton.joint_count());
  LocalToModelJob{&f.skeleton, &pose, Transform::Identity(), model}.run();
  return model;
}

class GltfAgainstAssimp : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    MARIONETTE_REQUIRE_SHARED_DATA();
    path_ = testing::shared_data(GetParam()).string();
    scene_ = importer_.ReadFile(path_, 0);
    ASSERT_NE(scene_, nullptr) << importer_.GetErrorString();
  }
  std::string path_;
  Assimp::Importer importer_;
  const aiScene* scene_ = nullptr;
};

std::string test_name(const ::testing::TestParamInfo<const char*>& test) {
  return std::filesystem::path(test.param).stem().string();
}

class JointsAgainstAssimp : public GltfAgainstAssimp {};

// Joints match by name; assimp calls an unnamed node by its JSON path ("nodes[3]"), as read_gltf does.
TEST_P(JointsAgainstAssimp, WorldMatricesAtTimeZero) {
  const GltfFile f = read_gltf(path_);
  std::multimap<std::string, Eigen::Matrix4d> theirs;
  world_at_start(scene_->mRootNode, scene_->mNumAnimations > 0 ? scene_->mAnimations[0] : nullptr,
                 Eigen::Matrix4d::Identity(), theirs);
  const std::vector<Transform> ours = our_world_at_start(f);
  int compared = 0;
  for (int j = 0; j < f.skeleton.joint_count(); ++j) {
    const auto [first, last] = theirs.equal_range(f.skeleton.joint(j).name);
    ASSERT_NE(first, last) << f.skeleton.joint(j).name << " is not in assimp's tree";
    if (std::next(first) != last) continue;  // a name assimp's tree has twice: ambiguous
    const Eigen::Matrix<double, 3, 4> difference = ours[j].matrix() - first->second.topRows<3>();
    EXPECT_LT(difference.cwiseAbs().maxCoeff(), 1e-5 * std::max(1.0, first->second.cwiseAbs().maxCoeff()))
        << f.skeleton.joint(j).name;
    ++compared;
  }
  EXPECT_GT(compared, f.skeleton.joint_count() / 2);
}

// Not BrainStem.glb: assimp leaves out its joints, which are outside the scene.
INSTANTIATE_TEST_SUITE_P(SharedData, JointsAgainstAssimp,
                         ::testing::Values("skinned/gltf/CesiumMan/cesium_man.gltf", "skinned/gltf/Fox/Fox.glb",
                                           "skinned/gltf/Greenman/greenman.glb", "skinned/gltf/QuadSkin/quad_skin.glb",
                                           "skinned/gltf/RiggedFigure/RiggedFigure.glb",
                                           "skinned/gltf/RiggedSimple/rigged_simple.gltf",
                                           "skinned/gltf/Robot/robot.glb", "skinned/gltf/SimpleSkin/simple_skin.gltf"),
                         test_name);

class BindPoseAgainstAssimp : public GltfAgainstAssimp {};

TEST_P(BindPoseAgainstAssimp, RestPoseSkinIsTheBindPoseMesh) {
  const GltfFile f = read_gltf(path_);
  ASSERT_EQ(f.meshes.size(), scene_->mNumMeshes);
  const Pose pose = rest_pose(f.skeleton);
  std::vector<Transform> model(f.skeleton.joint_count()), matrices(model.size());
  LocalToModelJob{&f.skeleton, &pose, Transform::Identity(), model}.run();
  for (unsigned m = 0; m < scene_->mNumMeshes; ++m) {
    const aiMesh* theirs = scene_->mMeshes[m];
    const SkinnedMesh& ours = f.meshes[m];
    ASSERT_EQ(ours.vertex_count(), theirs->mNumVertices) << ours.name;
    Eigen::Matrix4d node_world;
    ASSERT_NE(node_with_mesh(scene_->mRootNode, m, node_world, Eigen::Matrix4d::Identity()), nullptr);
    SkinningMatricesJob{model, ours.inverse_bind, matrices}.run();
    std::vector<Eigen::Vector3d> positions(ours.vertex_count()), normals(ours.vertex_count());
    reference_skinning(SkinningMethod::Linear, ours, matrices, positions, normals);
    double worst = 0.0, size = 0.0;
    for (unsigned v = 0; v < theirs->mNumVertices; ++v) {
      const aiVector3D& p = theirs->mVertices[v];
      const Eigen::Vector3d expected = (node_world * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>();
      worst = std::max(worst, (positions[v] - expected).cwiseAbs().maxCoeff());
      size = std::max(size, expected.cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-4 * std::max(1.0, size)) << ours.name;
  }
}

// The files whose rest pose is their bind pose: joint world x inverse bind is the mesh node's world matrix.
// (simple_skin and rigged_simple bind elsewhere; BrainStem's joints are outside the scene that places its
// mesh node.)
INSTANTIATE_TEST_SUITE_P(SharedData, BindPoseAgainstAssimp,
                         ::testing::Values("skinned/gltf/CesiumMan/cesium_man.gltf", "skinned/gltf/Fox/Fox.glb",
                                           "skinned/gltf/Greenman/greenman.glb", "skinned/gltf/QuadSkin/quad_skin.glb",
                                           "skinned/gltf/RiggedFigure/RiggedFigure.glb",
                                           "skinned/gltf/Robot/robot.glb"),
                         test_name);

}  // namespace
}  // namespace marionette
