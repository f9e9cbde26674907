#pragma once
// A skinned mesh's vertices at a pose, by the skinning module's double-precision reference (linear blend).
#include <vector>

#include <Eigen/Core>

#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skinning/reference_skinning.hpp"
#include "marionette/skinning/skinned_mesh.hpp"
#include "marionette/skinning/skinning_job.hpp"

namespace marionette::testing {

inline std::vector<Eigen::Vector3d> posed_skin(const Skeleton& skeleton, const Pose& pose, const SkinnedMesh& mesh) {
  std::vector<Transform> model(skeleton.joint_count());
  std::vector<Transform> matrices(skeleton.joint_count());
  LocalToModelJob{&skeleton, &pose, Transform::Identity(), model}.run();
  SkinningMatricesJob{model, mesh.inverse_bind, matrices}.run();
  std::vector<Eigen::Vector3d> positions(mesh.vertex_count());
  std::vector<Eigen::Vector3d> normals(mesh.vertex_count());
  reference_skinning(SkinningMethod::Linear, mesh, matrices, positions, normals);
  return positions;
}

}  // namespace marionette::testing
