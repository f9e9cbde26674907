#pragma once
// The SIMD loops behind SkinningJob (internal): one source compiled by Highway for SSE4, AVX2 and AVX-512
// (and a portable baseline), the best one that the SIMD target in force allows picked at run time.
#include <cstddef>
#include <cstdint>

#include "marionette/skinning/packed_skin.hpp"

namespace marionette::detail {

enum class KernelMode { Linear, DualQuaternion, DualQuaternionWithStretch };

struct SkinningKernel {
  KernelMode mode = KernelMode::Linear;
  const PackedSkin* skin = nullptr;
  // Per joint: the 3x4 matrix [A | t] row by row, 12 floats (Linear: M_i; with stretch: [S_i | 0]).
  const FloatLanes* matrices = nullptr;
  // Per joint: the dual quaternion's real x y z w, then dual x y z w, in lanes 0 to 7; then each negated.
  const FloatLanes* dual_quaternions = nullptr;
  // Per joint pair of the skin (PackedSkin::joint_pairs): the record of its second joint in dual_quaternions,
  // the negated one where it lies in the other hemisphere from the first joint's.
  const std::uint32_t* pair_records = nullptr;
  float* positions = nullptr;  // x y z per vertex
  float* normals = nullptr;
};

// Skins the vertices of blocks [begin, end).
void skin_blocks(const SkinningKernel& kernel, std::size_t begin, std::size_t end);

}  // namespace marionette::detail
