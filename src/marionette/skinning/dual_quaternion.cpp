#include "marionette/skinning/dual_quaternion.hpp"

#include <Eigen/SVD>

namespace marionette {

DualQuaternion DualQuaternion::from_rigid(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation) {
  DualQuaternion q;
  q.real = rotation.normalized();
  const Eigen::Quaterniond t(0.0, translation.x(), translation.y(), translation.z());
  q.dual.coeffs() = 0.5 * (t * q.real).coeffs();
  return q;
}

Transform DualQuaternion::to_transform() const {
  Transform m;
  m.linear() = rotation().toRotationMatrix();
  m.translation() = translation();
  return m;
}

RigidAndStretch polar_decompose(const Transform& m) {
  // A = U diag(s) V^T gives R = U V^T and S = V diag(s) V^T; a mirror (det U V^T = -1) flips the last
  // singular direction, the least stretched one, in both.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m.linear(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  Eigen::Vector3d s = svd.singularValues();
  if ((u * svd.matrixV().transpose()).determinant() < 0.0) {
    u.col(2) = -u.col(2);
    s.z() = -s.z();
  }
  const Eigen::Matrix3d rotation = u * svd.matrixV().transpose();
  RigidAndStretch out;
  out.rigid = DualQuaternion::from_rigid(Eigen::Quaterniond(rotation), m.translation());
  out.stretch = svd.matrixV() * s.asDiagonal() * svd.matrixV().transpose();
  return out;
}

bool is_rigid(const Transform& m, double tolerance) {
  const Eigen::Matrix3d a = m.linear();
  return (a.transpose() * a - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= tolerance && a.determinant() > 0.0;
}

RigidAndStretch rigid_and_stretch(const Transform& m) {
  if (!is_rigid(m)) return polar_decompose(m);
  return {DualQuaternion::from_rigid(Eigen::Quaterniond(m.linear()), m.translation())};
}

}  // namespace marionette
