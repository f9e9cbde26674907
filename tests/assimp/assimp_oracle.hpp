#pragma once
// assimp's own scene as the oracle for read_assimp: node world transforms composed up the parent pointers,
// animation keys interpolated as assimp documents them (positions and scales linearly, rotations by
// aiQuaternion::Interpolate, the end keys held), and linear blend skinning from aiBone offset matrices. None of
// it goes through read_assimp's code.
#include <assimp/anim.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace marionette::testing {

// The import read_assimp documents: pivots folded, triangulated, identical vertices joined.
inline const aiScene* import_as_documented(Assimp::Importer& importer, const std::filesystem::path& path) {
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
  return importer.ReadFile(path.string(),
                           aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_ValidateDataStructure);
}

inline Eigen::Matrix4d to_matrix(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c) e(r, c) = m[r][c];
  return e;
}

// Depth first, children in order: the documented joint order.
inline void collect_nodes(const aiNode* node, std::vector<const aiNode*>& out) {
  out.push_back(node);
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect_nodes(node->mChildren[c], out);
}

template <class Key>
std::pair<unsigned, double> bracket(const Key* keys, unsigned count, double tick) {
  if (count == 1 || tick <= keys[0].mTime) return {0, 0.0};
  for (unsigned k = 0; k + 1 < count; ++k)
    if (tick < keys[k + 1].mTime) return {k, (tick - keys[k].mTime) / (keys[k + 1].mTime - keys[k].mTime)};
  return {count - 1, 0.0};
}

inline aiVector3D lerp_keys(const aiVectorKey* keys, unsigned count, double tick) {
  const auto [k, u] = bracket(keys, count, tick);
  if (u == 0.0) return keys[k].mValue;
  return keys[k].mValue + static_cast<float>(u) * (keys[k + 1].mValue - keys[k].mValue);
}

inline aiQuaternion slerp_keys(const aiQuatKey* keys, unsigned count, double tick) {
  const auto [k, u] = bracket(keys, count, tick);
  if (u == 0.0) return keys[k].mValue;
  aiQuaternion q;
  aiQuaternion::Interpolate(q, keys[k].mValue, keys[k + 1].mValue, static_cast<float>(u));
  return q.Normalize();
}

// World transform of every node (in collect_nodes order) at `tick` of `animation`, or at rest without one.
inline std::vector<Eigen::Matrix4d> node_world(const aiScene& scene, const aiAnimation* animation, double tick) {
  std::map<std::string, const aiNodeAnim*> channels;
  if (animation != nullptr)
    for (unsigned c = 0; c < animation->mNumChannels; ++c)
      channels[animation->mChannels[c]->mNodeName.C_Str()] = animation->mChannels[c];
  std::vector<const aiNode*> nodes;
  collect_nodes(scene.mRootNode, nodes);
  std::map<const aiNode*, Eigen::Matrix4d> world;
  std::vector<Eigen::Matrix4d> out;
  for (const aiNode* node : nodes) {
    aiMatrix4x4 local = node->mTransformation;
    if (const auto it = channels.find(node->mName.C_Str()); it != channels.end()) {
      const aiNodeAnim& ch = *it->second;
      local = aiMatrix4x4(lerp_keys(ch.mScalingKeys, ch.mNumScalingKeys, tick),
                          slerp_keys(ch.mRotationKeys, ch.mNumRotationKeys, tick),
                          lerp_keys(ch.mPositionKeys, ch.mNumPositionKeys, tick));
    }
    const Eigen::Matrix4d parent = node->mParent ? world.at(node->mParent) : Eigen::Matrix4d::Identity();
    world[node] = parent * to_matrix(local);
    out.push_back(world[node]);
  }
  return out;
}

// Linear blend skinning of one aiMesh with the given node world transforms (weights normalised per vertex; a
// mesh without bones follows `node_world_of_mesh`).
inline std::vector<Eigen::Vector3d> skin_mesh(const aiScene& scene, const aiMesh& mesh,
                                              const std::vector<Eigen::Matrix4d>& world,
                                              const Eigen::Matrix4d& node_world_of_mesh) {
  std::vector<const aiNode*> nodes;
  collect_nodes(scene.mRootNode, nodes);
  std::vector<Eigen::Vector4d> sum(mesh.mNumVertices, Eigen::Vector4d::Zero());
  std::vector<double> weight(mesh.mNumVertices, 0.0);
  for (unsigned b = 0; b < mesh.mNumBones; ++b) {
    const aiBone& bone = *mesh.mBones[b];
    const aiNode* node = scene.mRootNode->FindNode(bone.mName);
    const std::size_t index = std::find(nodes.begin(), nodes.end(), node) - nodes.begin();
    const Eigen::Matrix4d m = world[index] * to_matrix(bone.mOffsetMatrix);
    for (unsigned w = 0; w < bone.mNumWeights; ++w) {
      const aiVertexWeight& vw = bone.mWeights[w];
      const aiVector3D& p = mesh.mVertices[vw.mVertexId];
      sum[vw.mVertexId] += vw.mWeight * (m * Eigen::Vector4d(p.x, p.y, p.z, 1.0));
      weight[vw.mVertexId] += vw.mWeight;
    }
  }
  std::vector<Eigen::Vector3d> out;
  for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
    const aiVector3D& p = mesh.mVertices[v];
    const Eigen::Vector4d rigid = node_world_of_mesh * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
    out.push_back(weight[v] > 0.0 ? Eigen::Vector3d(sum[v].head<3>() / weight[v]) : Eigen::Vector3d(rigid.head<3>()));
  }
  return out;
}

}  // namespace marionette::testing
