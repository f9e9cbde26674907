#pragma once
// The plain per-vertex Eigen loop that SkinningJob is measured against: plain_skinning.cpp compiled once per
// instruction set into a library of its own (hidden visibility, so that no Eigen code built for one set is
// linked into another's callers). Plain arrays only at the boundary: Eigen's alignment differs between sets.
#include <cstddef>
#include <cstdint>

namespace marionette::bench {

struct PlainSkin {
  std::size_t vertices = 0;
  int influences = 1;
  const float* positions = nullptr;  // x y z per vertex
  const float* normals = nullptr;
  const std::uint16_t* joints = nullptr;  // `influences` per vertex
  const float* weights = nullptr;
  const float* matrices = nullptr;  // per joint, the 3x4 matrix column by column
  float* out_positions = nullptr;
  float* out_normals = nullptr;
};

// Linear blend skinning as it reads: the blend of the vertex's matrices, the position through it, the normal
// through the cofactor of its 3x3, renormalised. -msse4.2, -mavx2 -mfma and -march=x86-64-v4 builds.
void plain_skinning_sse4(const PlainSkin& skin);
void plain_skinning_avx2(const PlainSkin& skin);
void plain_skinning_avx512(const PlainSkin& skin);

}  // namespace marionette::bench
