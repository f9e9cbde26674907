#pragma once
// Skinning in double precision, one vertex at a time, the formulas as written: the meaning of SkinningJob,
// which the tests hold it to, and a baseline for the benchmarks.
#include <span>

#include <Eigen/Core>

#include "marionette/math/transform.hpp"
#include "marionette/skinning/skinned_mesh.hpp"
#include "marionette/skinning/skinning_job.hpp"

namespace marionette {

// matrices: M_i, one per joint of the mesh; positions and normals: one per vertex. Throws
// std::invalid_argument for other sizes.
void reference_skinning(SkinningMethod method, const SkinnedMesh& mesh, std::span<const Transform> matrices,
                        std::span<Eigen::Vector3d> positions, std::span<Eigen::Vector3d> normals);

// The cofactor matrix det(A) A^-T: the inverse transpose up to a positive factor when det A > 0, and defined
// for singular A. Normals go through it.
Eigen::Matrix3d cofactor(const Eigen::Matrix3d& a);

}  // namespace marionette
