// World joint positions from our pipeline (read_bvh, ChannelAnimation, ChannelSamplingJob, LocalToModelJob)
// against assimp's BVH importer: its node hierarchy and its per-frame animation keys, composed down the tree
// here.
// assimp builds each joint's rotation as R(a1) R(a2) R(a3) over the listed channels (in float) and uses the
// position channels in place of the OFFSET, the same convention as ours.
#include <assimp/anim.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "marionette/animation/channel_animation.hpp"
#include "marionette/animation/sampling.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skeleton/pose.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) e(r, c) = static_cast<double>(m[static_cast<unsigned>(r)][static_cast<unsigned>(c)]);
  return e;
}

// The key of `frame` (assimp keys every frame, at time = frame), or the only key.
template <class Key>
const Key& key_at(const Key* keys, unsigned count, int frame) {
  return count == 1 ? keys[0] : keys[frame];
}

// World position of every assimp node at `frame`, by name.
std::map<std::string, Eigen::Vector3d> assimp_world_positions(const aiScene& scene, int frame) {
  std::map<std::string, const aiNodeAnim*> channels;
  const aiAnimation& anim = *scene.mAnimations[0];
  for (unsigned c = 0; c < anim.mNumChannels; ++c) channels[anim.mChannels[c]->mNodeName.C_Str()] = anim.mChannels[c];

  std::map<std::string, Eigen::Vector3d> positions;
  std::vector<std::pair<const aiNode*, Eigen::Matrix4d>> stack = {{scene.mRootNode, Eigen::Matrix4d::Identity()}};
  while (!stack.empty()) {
    const auto [node, parent] = stack.back();
    stack.pop_back();
    Eigen::Matrix4d local = to_eigen(node->mTransformation);
    if (const auto it = channels.find(node->mName.C_Str()); it != channels.end()) {
      const aiNodeAnim& a = *it->second;
      const aiVector3D& p = key_at(a.mPositionKeys, a.mNumPositionKeys, frame).mValue;
      const aiQuaternion& q = key_at(a.mRotationKeys, a.mNumRotationKeys, frame).mValue;
      local.setIdentity();
      local.topLeftCorner<3, 3>() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
      local.topRightCorner<3, 1>() = Eigen::Vector3d(p.x, p.y, p.z);
    }
    const Eigen::Matrix4d world = parent * local;
    positions[node->mName.C_Str()] = world.topRightCorner<3, 1>();
    for (unsigned c = 0; c < node->mNumChildren; ++c) stack.emplace_back(node->mChildren[c], world);
  }
  return positions;
}

void cross_check(const std::string& relative) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  SCOPED_TRACE(relative);
  const std::filesystem::path path = testing::shared_data(relative);
  const BvhFile bvh = read_bvh(path);
  const Skeleton& s = bvh.skeleton;

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumAnimations, 1u);
  EXPECT_EQ(scene->mAnimations[0]->mDuration, bvh.motion.frame_count - 1);

  const ChannelAnimation animation = ChannelAnimationBuilder{}(s, bvh.motion);
  Pose pose(s.joint_count());
  std::vector<Transform> model(s.joint_count());
  std::vector<Eigen::Vector3d> tips(s.end_sites().size());

  // Tolerance relative to the size of the skeleton in its rest pose (assimp works in float).
  Pose rest = rest_pose(s);
  LocalToModelJob{&s, &rest, Transform::Identity(), model}.run();
  Eigen::AlignedBox3d box;
  for (const Transform& t : model) box.extend(t.translation());
  const double tolerance = 1e-4 * box.sizes().maxCoeff();
  ASSERT_GT(tolerance, 0.0);

  const int n = bvh.motion.frame_count;
  for (const int frame : {0, 1, n / 3, n / 2, n - 2, n - 1}) {
    SCOPED_TRACE(frame);
    ChannelSamplingJob{&animation, frame * bvh.motion.frame_time, WrapMode::Clamp, &pose}.run();
    LocalToModelJob{&s, &pose, Transform::Identity(), model}.run();
    end_site_positions(s, model, tips);
    const std::map<std::string, Eigen::Vector3d> theirs = assimp_world_positions(*scene, frame);
    double worst = 0.0;
    for (int j = 0; j < s.joint_count(); ++j) {
      const auto it = theirs.find(s.joint(j).name);
      ASSERT_NE(it, theirs.end()) << s.joint(j).name << " is not an assimp node";
      worst = std::max(worst, (it->second - model[j].translation()).norm());
      EXPECT_LE((it->second - model[j].translation()).norm(), tolerance) << s.joint(j).name;
    }
    // assimp names an End Site "EndSite_<parent>"; every parent here has one at most.
    for (std::size_t e = 0; e < tips.size(); ++e) {
      const std::string name = "EndSite_" + s.joint(s.end_sites()[e].parent).name;
      const auto it = theirs.find(name);
      ASSERT_NE(it, theirs.end()) << name;
      EXPECT_LE((it->second - tips[e]).norm(), tolerance) << name;
    }
    EXPECT_EQ(theirs.size(), static_cast<std::size_t>(s.joint_count()) + tips.size());
    ::testing::Test::RecordProperty("worst_" + std::to_string(frame),
                                    fmt::format("{:.3g}", worst / box.sizes().maxCoeff()));
  }
}

TEST(BvhAssimpCrossCheck, Cmu0101) { cross_check("bvh/cmu/01_01.bvh"); }
TEST(BvhAssimpCrossCheck, BoxingToes) { cross_check("bvh/misc/Boxing_Toes.bvh"); }
TEST(BvhAssimpCrossCheck, SambaMixedOrders) { cross_check("bvh/misc/samba_dancing_mixed_orders.bvh"); }

}  // namespace
}  // namespace marionette
