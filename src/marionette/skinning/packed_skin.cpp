#include "marionette/skinning/packed_skin.hpp"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

namespace marionette {

PackedSkin::PackedSkin(const SkinnedMesh& mesh)
    : vertex_count_(mesh.vertex_count()), joint_count_(mesh.joint_count()), influences_(mesh.influences_per_vertex) {
  const std::size_t k = influences_;
  // The jobs index the joint palette without checks.
  if (k < 1 || k > kMaxInfluences || mesh.normals.size() != vertex_count_ || mesh.joints.size() != vertex_count_ * k ||
      mesh.weights.size() != vertex_count_ * k ||
      std::any_of(mesh.joints.begin(), mesh.joints.end(), [&](std::uint16_t j) { return j >= joint_count_; }))
    throw std::invalid_argument("PackedSkin: the mesh is not as validate_skinned_mesh leaves it");
  attributes_.resize(block_count() * (6 + k));
  joints_.resize(block_count() * k);
  pairs_.resize(block_count() * (k - 1));
  std::unordered_map<std::uint32_t, std::uint32_t> pair_index;  // first << 16 | other -> index
  for (std::size_t b = 0; b < block_count(); ++b) {
    FloatLanes* a = &attributes_[b * (6 + k)];
    std::array<std::uint16_t, kBlock>* j = &joints_[b * k];
    for (std::size_t lane = 0; lane < kBlock; ++lane) {
      const std::size_t v = b * kBlock + lane;
      if (v >= vertex_count_) {
        a[5].lanes[lane] = 1.0f;  // normal +z
        a[6].lanes[lane] = 1.0f;  // all weight on joint 0
        continue;
      }
      for (int c = 0; c < 3; ++c) {
        a[c].lanes[lane] = mesh.positions[v][c];
        a[3 + c].lanes[lane] = mesh.normals[v][c];
      }
      for (std::size_t i = 0; i < k; ++i) {
        a[6 + i].lanes[lane] = mesh.weights[v * k + i];
        j[i][lane] = mesh.joints[v * k + i];
      }
    }
    // Padding lanes too (joint 0 throughout): the kernels skin whole groups.
    for (std::size_t i = 1; i < k; ++i)
      for (std::size_t lane = 0; lane < kBlock; ++lane) {
        const std::array<std::uint16_t, 2> pair = {j[0][lane], j[i][lane]};
        const auto [at, added] = pair_index.try_emplace(std::uint32_t{pair[0]} << 16 | pair[1],
                                                        static_cast<std::uint32_t>(joint_pairs_.size()));
        if (added) joint_pairs_.push_back(pair);
        pairs_[b * (k - 1) + i - 1][lane] = at->second;
      }
  }
}

}  // namespace marionette
