#include "marionette/skinning/reference_skinning.hpp"

#include <stdexcept>
#include <vector>

#include "marionette/skinning/dual_quaternion.hpp"

namespace marionette {
namespace {

using Matrix34 = Eigen::Matrix<double, 3, 4>;

void linear_blend(const SkinnedMesh& mesh, std::span<const Transform> matrices, std::span<Eigen::Vector3d> positions,
                  std::span<Eigen::Vector3d> normals) {
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    Matrix34 blend = Matrix34::Zero();
    for (int k = 0; k < mesh.influences_per_vertex; ++k)
      blend += double{mesh.vertex_weights(v)[k]} * matrices[mesh.vertex_joints(v)[k]].matrix();
    const Eigen::Matrix3d a = blend.leftCols<3>();
    positions[v] = a * mesh.positions[v].cast<double>() + blend.col(3);
    normals[v] = (cofactor(a) * mesh.normals[v].cast<double>()).normalized();
  }
}

void dual_quaternion_blend(const SkinnedMesh& mesh, std::span<const Transform> matrices,
                           std::span<Eigen::Vector3d> positions, std::span<Eigen::Vector3d> normals) {
  std::vector<RigidAndStretch> joints(matrices.size());
  for (std::size_t j = 0; j < matrices.size(); ++j) joints[j] = polar_decompose(matrices[j]);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const auto vertex_joints = mesh.vertex_joints(v);
    const Eigen::Quaterniond& pivot = joints[vertex_joints[0]].rigid.real;
    Eigen::Matrix3d stretch = Eigen::Matrix3d::Zero();
    DualQuaternion blend;
    blend.real.coeffs().setZero();
    for (int k = 0; k < mesh.influences_per_vertex; ++k) {
      const RigidAndStretch& joint = joints[vertex_joints[k]];
      const double w = mesh.vertex_weights(v)[k];
      // q and -q are the same rotation: take the one on the pivot's side, so the blend follows the short arc.
      const double sign = joint.rigid.real.dot(pivot) < 0.0 ? -1.0 : 1.0;
      stretch += w * joint.stretch;
      blend.real.coeffs() += sign * w * joint.rigid.real.coeffs();
      blend.dual.coeffs() += sign * w * joint.rigid.dual.coeffs();
    }
    const Eigen::Matrix3d rotation = blend.rotation().toRotationMatrix();
    positions[v] = rotation * (stretch * mesh.positions[v].cast<double>()) + blend.translation();
    normals[v] = (rotation * (cofactor(stretch) * mesh.normals[v].cast<double>())).normalized();
  }
}

}  // namespace

Eigen::Matrix3d cofactor(const Eigen::Matrix3d& a) {
  Eigen::Matrix3d c;
  c << a.col(1).cross(a.col(2)), a.col(2).cross(a.col(0)), a.col(0).cross(a.col(1));
  return c;
}

void reference_skinning(SkinningMethod method, const SkinnedMesh& mesh, std::span<const Transform> matrices,
                        std::span<Eigen::Vector3d> positions, std::span<Eigen::Vector3d> normals) {
  if (matrices.size() != mesh.joint_count() || positions.size() != mesh.vertex_count() ||
      normals.size() != mesh.vertex_count() || mesh.normals.size() != mesh.vertex_count())
    throw std::invalid_argument("reference_skinning: buffer sizes do not match the mesh");
  if (method == SkinningMethod::Linear)
    linear_blend(mesh, matrices, positions, normals);
  else
    dual_quaternion_blend(mesh, matrices, positions, normals);
}

}  // namespace marionette
