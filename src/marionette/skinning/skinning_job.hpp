#pragma once
// Skinning on the CPU: M_i = T_i B_i^-1 per joint, then each vertex moved by the blend of its joints' M_i.
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "marionette/math/transform.hpp"
#include "marionette/skinning/packed_skin.hpp"

namespace marionette {

struct SkinningMatricesJob {
  std::span<const Transform> model;         // T_i, from LocalToModelJob
  std::span<const Transform> inverse_bind;  // B_i^-1, SkinnedMesh::inverse_bind
  std::span<Transform> output;              // M_i, one per joint, owned by the caller

  bool validate() const;
  // Returns false, computing nothing, when validate() fails.
  bool run() const;
};

enum class SkinningMethod : std::uint8_t {
  // p' = (sum_i w_i M_i) p; normals by the inverse transpose (cofactor) of the blended 3x3, renormalised.
  Linear,
  // Kavan et al. 2008: the joints' unit dual quaternions, each flipped into the hemisphere of the heaviest,
  // blended and normalised. Joints with scale or shear take two phases: M_i = [R_i | t_i] S_i, the S_i
  // blended
  // linearly first (as Linear does), then the rigid parts by dual quaternions.
  DualQuaternion,
};

// Single precision, SIMD (the best of SSE4, AVX2 or AVX-512 that the SIMD target in force allows, chosen at
// run time: see marionette/platform/simd_target.hpp; portable code on any other) and, for large meshes, several threads
// (oneTBB). Agrees with reference_skinning to a few 1e-7 (positions relative to the mesh's size); a normal whose blend
// nearly collapses (opposed rotations) keeps fewer digits.
struct SkinningJob {
  SkinningMethod method = SkinningMethod::Linear;
  std::span<const Transform> matrices;  // M_i, from SkinningMatricesJob: skin->joint_count() of them
  const PackedSkin* skin = nullptr;
  std::span<Eigen::Vector3f> positions;  // skin->vertex_count(), owned by the caller
  std::span<Eigen::Vector3f> normals;    // skin->vertex_count(), owned by the caller, unit length
  // At most this many threads; 1 runs on the calling thread only, and so do meshes under 16 384 vertices.
  int threads = 1;

  bool validate() const;
  // Returns false, computing nothing, when validate() fails. Allocates the joints' single-precision palette
  // (for dual quaternions also each negated, and a record for each of the skin's joint pairs).
  bool run() const;
};

}  // namespace marionette
