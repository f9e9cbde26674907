#include "marionette/math/slerp.hpp"
#include "marionette/math/transform.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace marionette {
namespace {

Eigen::Quaterniond random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

TEST(Slerp, PolynomialSineMatchesTheLibraryOnAQuarterTurn) {
  for (int i = 0; i <= 1000; ++i) {
    const double x = kPi / 2 * i / 1000.0;
    EXPECT_NEAR(sin_quarter_turn(Eigen::Array2d(x, x))[0], std::sin(x), 1e-13);
  }
}

TEST(Slerp, ShortSeriesIsExactOnSmallArcs) {
  for (int i = 0; i <= 1000; ++i) {
    const double x = 0.125 * i / 1000.0;
    EXPECT_NEAR(sin_small(Eigen::Array2d(x, x))[0], std::sin(x), 4e-17);  // rounding only
  }
}

TEST(Slerp, MatchesEigenSlerpOnSmallArcs) {
  std::mt19937 rng(4);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Quaterniond a = random_rotation(rng);
    const Eigen::Vector3d axis = Eigen::Vector3d::Random().normalized();
    const double angle = 0.25 * (i + 1) / 2000.0;  // arcs up to 0.125 and a little past
    const Eigen::Quaterniond b = a * Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
    const double t = (i % 7) / 6.0;
    EXPECT_NEAR(a.angularDistance(slerp_shortest(a, b, t)), angle * t, 1e-14);
  }
}

TEST(Slerp, MatchesEigenSlerpAlongTheShortestPath) {
  std::mt19937 rng(3);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Quaterniond a = random_rotation(rng);
    const Eigen::Quaterniond b = random_rotation(rng);
    const double t = (i % 11) / 10.0;
    const Eigen::Quaterniond ours = slerp_shortest(a, b, t);
    const Eigen::Quaterniond eigen = a.slerp(t, b);  // Eigen's slerp also takes the shorter arc
    EXPECT_NEAR(std::abs(ours.dot(eigen)), 1.0, 1e-12);
    EXPECT_NEAR(ours.norm(), 1.0, 1e-12);
  }
}

TEST(Slerp, ConstantAngularSpeed) {
  const Eigen::Quaterniond a = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond b(Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitY()));
  for (int i = 0; i <= 10; ++i) {
    const double t = i / 10.0;
    EXPECT_NEAR(a.angularDistance(slerp_shortest(a, b, t)), 2.5 * t, 1e-12);
  }
}

TEST(Slerp, TinyArcsAndIdenticalKeys) {
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(slerp_shortest(a, a, 0.5).isApprox(a, 1e-15));
  const Eigen::Quaterniond b = a * Eigen::Quaterniond(Eigen::AngleAxisd(1e-7, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(a.angularDistance(slerp_shortest(a, b, 0.25)), 0.25e-7, 1e-15);
}

TEST(Slerp, FlipsIntoTheFirstHemisphere) {
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  Eigen::Quaterniond b(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  b.coeffs() = -b.coeffs();
  const Eigen::Quaterniond mid = slerp_shortest(a, b, 0.5);
  EXPECT_NEAR(Eigen::AngleAxisd(mid).angle(), 0.2, 1e-12);
}

}  // namespace
}  // namespace marionette
