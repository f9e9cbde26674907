#pragma once
// Splitting an affine matrix into the translation, rotation and per-axis scale that joints store, for
// importers whose files give node transforms as matrices (FBX and COLLADA through assimp, glTF "matrix").
#include <Eigen/Geometry>

namespace marionette {

struct TrsDecomposition {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // unit
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  // Largest entry of |R S - A| for M's 3x3 part A, relative to A's largest entry: about 1e-7 for a float
  // matrix that is TRS, larger where M shears (which TRS cannot hold).
  double residual = 0.0;
};

// M = T R S with S = diag(scale). The scale of each axis is the length of M's column; a mirroring M
// (negative determinant) gets all three scales negated, so that R is a proper rotation. A zero column
// leaves that axis' scale 0 and the rotation identity. Scales within 1e-6 of +-1 become exactly +-1: a
// float matrix gives 0.99999994 for a unit axis, and a scale of exactly one lets forward kinematics skip
// scaling. The bottom row of M is ignored.
TrsDecomposition decompose_affine(const Eigen::Matrix4d& m);

}  // namespace marionette
