#include "marionette/skinning/dual_quaternion.hpp"

#include <random>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "skinning_fixtures.hpp"

namespace marionette {
namespace {

double max_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).cwiseAbs().maxCoeff(); }

TEST(DualQuaternion, HoldsTheRigidTransformItWasMadeFrom) {
  for (const Transform& m : testing::moderate_pose(20, 1, 3.0)) {
    const Eigen::Quaterniond r(m.linear());
    const DualQuaternion q = DualQuaternion::from_rigid(r, m.translation());
    EXPECT_NEAR(q.real.dot(q.dual), 0.0, 1e-15);  // unit: |q| = 1 + e 0
    EXPECT_LT(max_difference(q.to_transform().matrix(), m.matrix()), 1e-14);
    // -q is the same transform, and so is any positive multiple of a blend.
    DualQuaternion scaled = q;
    scaled.real.coeffs() *= -2.5;
    scaled.dual.coeffs() *= -2.5;
    EXPECT_LT(max_difference(scaled.to_transform().matrix(), m.matrix()), 1e-14);
  }
}

TEST(PolarDecompose, SplitsIntoARotationAndASymmetricStretch) {
  for (const Transform& m : testing::stretched_pose(20, 2)) {
    const RigidAndStretch split = polar_decompose(m);
    const Eigen::Matrix3d r = split.rigid.rotation().toRotationMatrix();
    EXPECT_LT(max_difference(split.stretch, split.stretch.transpose()), 1e-14);
    EXPECT_GT(split.stretch.determinant(), 0.0);
    EXPECT_LT(max_difference(r * split.stretch, m.linear()), 1e-13);
    EXPECT_LT(max_difference(split.rigid.translation(), m.translation()), 1e-14);
    // S = sqrt(A^T A): positive definite.
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(split.stretch).eigenvalues().minCoeff(), 0.0);
  }
}

TEST(PolarDecompose, RigidMatricesHaveNoStretch) {
  for (const Transform& m : testing::moderate_pose(20, 3, 3.0)) {
    const RigidAndStretch split = polar_decompose(m);
    EXPECT_LT(max_difference(split.stretch, Eigen::Matrix3d::Identity()), 1e-14);
    EXPECT_LT(max_difference(split.rigid.to_transform().matrix(), m.matrix()), 1e-14);
  }
}

TEST(PolarDecompose, AMirrorGoesToTheStretch) {
  Transform m(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  m.linear() *= Eigen::Vector3d(1.5, -0.5, 1.0).asDiagonal();
  m.translation() = Eigen::Vector3d(1, 2, 3);
  const RigidAndStretch split = polar_decompose(m);
  const Eigen::Matrix3d r = split.rigid.rotation().toRotationMatrix();
  EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  EXPECT_LT(max_difference(r * split.stretch, m.linear()), 1e-14);
  EXPECT_LT(max_difference(split.stretch, split.stretch.transpose()), 1e-14);
  EXPECT_NEAR(split.stretch.determinant(), -0.75, 1e-14);
}

TEST(IsRigid, AcceptsRotationsAndRejectsScaleShearAndMirrors) {
  for (const Transform& m : testing::moderate_pose(10, 4, 3.0)) EXPECT_TRUE(is_rigid(m));
  for (const Transform& m : testing::stretched_pose(10, 5)) EXPECT_FALSE(is_rigid(m));
  Transform mirror = Transform::Identity();
  mirror.linear().diagonal() << 1, -1, 1;
  EXPECT_FALSE(is_rigid(mirror));
  Transform almost = Transform::Identity();
  almost.linear() *= 1.0 + 1e-8;
  EXPECT_TRUE(is_rigid(almost));
}

TEST(RigidAndStretch, TakesRigidMatricesExactlyAndTheOthersByPolarDecomposition) {
  for (const Transform& m : testing::moderate_pose(10, 6, 3.0)) {
    const RigidAndStretch split = rigid_and_stretch(m);
    EXPECT_EQ(split.stretch, Eigen::Matrix3d::Identity());
    EXPECT_LT(max_difference(split.rigid.to_transform().matrix(), m.matrix()), 1e-14);
  }
  for (const Transform& m : testing::stretched_pose(10, 7)) {
    const RigidAndStretch split = rigid_and_stretch(m), polar = polar_decompose(m);
    EXPECT_EQ(split.stretch, polar.stretch);
    EXPECT_EQ(split.rigid.real.coeffs(), polar.rigid.real.coeffs());
  }
}

}  // namespace
}  // namespace marionette
