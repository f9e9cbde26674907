#pragma once
// A skinned mesh in the layout SkinningJob reads: blocks of 16 vertices, each block a structure of arrays,
// so that one SIMD load brings the same attribute of 16 (AVX-512), 8 (AVX2) or 4 (SSE) vertices.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "marionette/skinning/skinned_mesh.hpp"

namespace marionette {

// 16 floats on a cache line: one attribute of one block, or one joint's 3x4 matrix.
struct alignas(64) FloatLanes {
  std::array<float, 16> lanes{};
};

class PackedSkin {
 public:
  static constexpr std::size_t kBlock = 16;

  // `mesh` as validate_skinned_mesh leaves it (throws std::invalid_argument for mismatched sizes). Copies the
  // vertex data: build once per mesh. The last block is padded with vertices at the origin bound to joint 0.
  explicit PackedSkin(const SkinnedMesh& mesh);

  std::size_t vertex_count() const { return vertex_count_; }
  std::size_t joint_count() const { return joint_count_; }
  int influences() const { return influences_; }
  std::size_t block_count() const { return (vertex_count_ + kBlock - 1) / kBlock; }

  // Block b: position x, y, z, normal x, y, z, then the weight of each influence, heaviest first.
  const FloatLanes* attributes(std::size_t block) const { return &attributes_[block * (6 + influences_)]; }
  // Block b: the joint index of each influence.
  const std::array<std::uint16_t, kBlock>* joints(std::size_t block) const { return &joints_[block * influences_]; }
  // Block b: for each influence after the first, the index in joint_pairs() of (the vertex's first joint, this
  // influence's joint). Dual quaternion skinning decides a pair's hemisphere once per pose, not per vertex.
  const std::array<std::uint32_t, kBlock>* pairs(std::size_t block) const {
    return pairs_.data() + block * static_cast<std::size_t>(influences_ - 1);
  }
  // The distinct (first joint, other joint) pairs of the vertices, padding included.
  const std::vector<std::array<std::uint16_t, 2>>& joint_pairs() const { return joint_pairs_; }

 private:
  std::size_t vertex_count_ = 0;
  std::size_t joint_count_ = 0;
  int influences_ = 1;
  std::vector<FloatLanes> attributes_;
  std::vector<std::array<std::uint16_t, kBlock>> joints_;
  std::vector<std::array<std::uint32_t, kBlock>> pairs_;
  std::vector<std::array<std::uint16_t, 2>> joint_pairs_;
};

}  // namespace marionette
