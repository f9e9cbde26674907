#include "marionette/math/euler.hpp"
#include "marionette/math/transform.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace marionette {
namespace {

Eigen::Matrix3d product_of_axes(const Eigen::Vector3d& a, EulerOrder order) {
  return (Eigen::AngleAxisd(a[0], unit_axis(order.axes[0])) * Eigen::AngleAxisd(a[1], unit_axis(order.axes[1])) *
          Eigen::AngleAxisd(a[2], unit_axis(order.axes[2])))
      .toRotationMatrix();
}

TEST(EulerOrder, ParsesAndNamesAllTwelve) {
  ASSERT_EQ(kAllEulerOrders.size(), 12u);
  for (const EulerOrder& o : kAllEulerOrders) {
    const auto parsed = EulerOrder::parse(o.name());
    ASSERT_TRUE(parsed) << o.name();
    EXPECT_EQ(*parsed, o);
  }
  EXPECT_EQ(EulerOrder::parse("zyx")->name(), "ZYX");
  EXPECT_FALSE(EulerOrder::parse("XXY"));
  EXPECT_FALSE(EulerOrder::parse("XYY"));
  EXPECT_FALSE(EulerOrder::parse("XY"));
  EXPECT_FALSE(EulerOrder::parse("XYW"));
  EXPECT_TRUE(EulerOrder::parse("ZYZ")->is_proper());
  EXPECT_FALSE(EulerOrder::parse("ZXY")->is_proper());
}

TEST(Euler, ToMatrixIsTheProductOfAxisRotationsInOrder) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (const EulerOrder& o : kAllEulerOrders) {
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d a(angle(rng), angle(rng), angle(rng));
      EXPECT_TRUE(euler_to_matrix(a, o).isApprox(product_of_axes(a, o), 1e-12)) << o.name();
      const Eigen::Quaterniond q = euler_to_quaternion(a, o);
      EXPECT_NEAR(q.norm(), 1.0, 1e-12);
      EXPECT_TRUE(q.toRotationMatrix().isApprox(product_of_axes(a, o), 1e-12));
    }
  }
}

TEST(Euler, MatrixToEulerRoundTripsInEveryOrder) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (const EulerOrder& o : kAllEulerOrders) {
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector3d a(angle(rng), angle(rng), angle(rng));
      const Eigen::Matrix3d m = product_of_axes(a, o);
      const Eigen::Vector3d back = matrix_to_euler(m, o);
      EXPECT_TRUE(product_of_axes(back, o).isApprox(m, 1e-9)) << o.name() << " " << a.transpose();
      // The canonical ranges.
      if (o.is_proper()) {
        EXPECT_GE(back[1], 0.0);
        EXPECT_LE(back[1], kPi);
      } else {
        EXPECT_LE(std::abs(back[1]), kPi / 2 + 1e-12);
      }
      EXPECT_TRUE(product_of_axes(quaternion_to_euler(Eigen::Quaterniond(m), o), o).isApprox(m, 1e-9));
    }
  }
}

TEST(Euler, AnglesInsideTheCanonicalRangeComeBackExactly) {
  const Eigen::Vector3d a(0.3, -0.7, 1.1);
  for (const EulerOrder& o : kAllEulerOrders) {
    const Eigen::Vector3d in = o.is_proper() ? Eigen::Vector3d(0.3, 0.7, 1.1) : a;
    EXPECT_TRUE(matrix_to_euler(product_of_axes(in, o), o).isApprox(in, 1e-12)) << o.name();
  }
}

TEST(Euler, GimbalLockStillReproducesTheRotation) {
  for (const EulerOrder& o : kAllEulerOrders) {
    for (double middle : {kPi / 2, -kPi / 2, 0.0, kPi}) {
      const Eigen::Vector3d a(0.4, middle, -0.9);
      const Eigen::Matrix3d m = product_of_axes(a, o);
      const Eigen::Vector3d back = matrix_to_euler(m, o);
      EXPECT_TRUE(product_of_axes(back, o).isApprox(m, 1e-9)) << o.name() << " middle " << middle;
    }
  }
}

TEST(Euler, KnownSingleAxisRotations) {
  const EulerOrder zyx = *EulerOrder::parse("ZYX");
  const Eigen::Matrix3d rz = euler_to_matrix({kPi / 2, 0, 0}, zyx);
  EXPECT_TRUE((rz * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  const Eigen::Matrix3d rx = euler_to_matrix({0, 0, kPi / 2}, zyx);
  EXPECT_TRUE((rx * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
}

TEST(Euler, UnwrapPicksTheNearestTurn) {
  EXPECT_DOUBLE_EQ(unwrap_angle(-179.0, 179.0, 360.0), 181.0);
  EXPECT_DOUBLE_EQ(unwrap_angle(10.0, 725.0, 360.0), 730.0);
  EXPECT_DOUBLE_EQ(unwrap_angle(5.0, 0.0, 360.0), 5.0);
}

}  // namespace
}  // namespace marionette
