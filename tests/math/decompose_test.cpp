// decompose_affine, which the importers (FBX, COLLADA, glTF "matrix") use for rest transforms.
#include <gtest/gtest.h>

#include "marionette/math/decompose.hpp"

namespace marionette {
namespace {

Eigen::Matrix4d trs(const Eigen::Vector3d& t, const Eigen::Quaterniond& r, const Eigen::Vector3d& s) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = r.toRotationMatrix() * s.asDiagonal();
  m.topRightCorner<3, 1>() = t;
  return m;
}

TEST(Decompose, RecoversTranslationRotationAndScale) {
  const Eigen::Quaterniond r(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const TrsDecomposition d = decompose_affine(trs({1, -2, 3}, r, {2, 0.5, 3}));
  EXPECT_TRUE(d.translation.isApprox(Eigen::Vector3d(1, -2, 3)));
  EXPECT_LT(d.rotation.angularDistance(r), 1e-12);
  EXPECT_TRUE(d.scale.isApprox(Eigen::Vector3d(2, 0.5, 3)));
  EXPECT_LT(d.residual, 1e-12);
}

TEST(Decompose, AMirrorNegatesAllThreeScales) {
  // A reflection in z, as FBX bone tips exported from 3ds Max carry: R = 180 degrees about z, S = -1.
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(2, 2) = -1.0;
  const TrsDecomposition d = decompose_affine(m);
  EXPECT_EQ(d.scale, Eigen::Vector3d(-1, -1, -1));
  EXPECT_TRUE((d.rotation.toRotationMatrix() * d.scale.asDiagonal()).isApprox(m.topLeftCorner<3, 3>()));
  EXPECT_LT(d.residual, 1e-12);
}

TEST(Decompose, FloatNoiseOnAUnitScaleIsOne) {
  const Eigen::Quaterniond r(Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitY()));
  const Eigen::Matrix4d m = trs({0, 0, 0}, r, Eigen::Vector3d::Ones()).cast<float>().cast<double>();
  EXPECT_EQ(decompose_affine(m).scale, Eigen::Vector3d::Ones());
}

TEST(Decompose, ShearShowsInTheResidual) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 1) = 0.5;
  EXPECT_GT(decompose_affine(m).residual, 0.1);
}

TEST(Decompose, AZeroAxisKeepsTheRotationIdentity) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(1, 1) = 0.0;
  const TrsDecomposition d = decompose_affine(m);
  EXPECT_EQ(d.scale, Eigen::Vector3d(1, 0, 1));
  EXPECT_TRUE(d.rotation.isApprox(Eigen::Quaterniond::Identity()));
}

}  // namespace
}  // namespace marionette
