#pragma once
// Dual quaternions for skinning (Kavan, Collins, Zara, O'Sullivan: "Geometric skinning with approximate dual
// quaternion blending", ACM TOG 2008), and the split of a skinning matrix into the rigid part they can hold
// and the rest.
#include <Eigen/Geometry>

#include "marionette/math/transform.hpp"

namespace marionette {

// q = r + e d for the rigid transform p -> R(r) p + t, with d = t r / 2 (t as a pure quaternion). A blend
// (a weighted sum) is no longer unit; rotation() and translation() read it as its normalisation q / |r|.
struct DualQuaternion {
  Eigen::Quaterniond real = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond dual{0.0, 0.0, 0.0, 0.0};

  static DualQuaternion from_rigid(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation);

  Eigen::Quaterniond rotation() const { return real.normalized(); }
  // 2 d r* / |r|^2, vector part: the scalar part that a non-unit blend adds is what normalisation removes.
  Eigen::Vector3d translation() const { return 2.0 * (dual * real.conjugate()).vec() / real.squaredNorm(); }
  Transform to_transform() const;
};

// M = [R | t] [S | 0]: the polar decomposition A = R S of M's linear part (S = sqrt(A^T A), symmetric), R
// and t as a unit dual quaternion. R is a proper rotation: for a mirroring A (det < 0) the reflection goes to
// S, along A's least-stretched axis. A rigid M gives S = I.
struct RigidAndStretch {
  DualQuaternion rigid;
  Eigen::Matrix3d stretch = Eigen::Matrix3d::Identity();
};
RigidAndStretch polar_decompose(const Transform& m);

// A^T A = I within `tolerance` (entry-wise) and det A > 0: M moves points as its dual quaternion does.
bool is_rigid(const Transform& m, double tolerance = 1e-6);

// The split SkinningJob makes: a rigid M exactly (its rotation and translation, S = I), any other by
// polar_decompose.
RigidAndStretch rigid_and_stretch(const Transform& m);

}  // namespace marionette
