#include "marionette/math/decompose.hpp"

#include <cmath>

namespace marionette {

namespace {
constexpr double kUnitScaleTolerance = 1e-6;
}

TrsDecomposition decompose_affine(const Eigen::Matrix4d& m) {
  TrsDecomposition d;
  const Eigen::Matrix3d linear = m.topLeftCorner<3, 3>();
  d.translation = m.topRightCorner<3, 1>();
  d.scale = linear.colwise().norm().transpose();
  if (linear.determinant() < 0.0) d.scale = -d.scale;
  for (int axis = 0; axis < 3; ++axis)
    if (std::abs(std::abs(d.scale[axis]) - 1.0) < kUnitScaleTolerance) d.scale[axis] = d.scale[axis] > 0 ? 1.0 : -1.0;
  if (d.scale.cwiseAbs().minCoeff() > 0.0) {
    const Eigen::Matrix3d rotation = linear * d.scale.cwiseInverse().asDiagonal();
    d.rotation = Eigen::Quaterniond(rotation).normalized();
  }
  const Eigen::Matrix3d rebuilt = d.rotation.toRotationMatrix() * d.scale.asDiagonal();
  const double size = linear.cwiseAbs().maxCoeff();
  d.residual = size > 0.0 ? (rebuilt - linear).cwiseAbs().maxCoeff() / size : 0.0;
  return d;
}

}  // namespace marionette
