// Known answers and properties of linear blend and dual quaternion skinning, each checked on the double
// precision reference and on the fast single-precision SkinningJob.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "marionette/math/transform.hpp"
#include "marionette/skinning/synthetic_skin.hpp"
#include "skinning_fixtures.hpp"

namespace marionette {
namespace {

using testing::Implementation;
using testing::Skinned;

Transform rotation(double degrees, const Eigen::Vector3d& axis,
                   const Eigen::Vector3d& pivot = Eigen::Vector3d::Zero()) {
  return Eigen::Translation3d(pivot) * Eigen::AngleAxisd(degrees * kDegreesToRadians, axis.normalized()) *
         Eigen::Translation3d(-pivot);
}
Transform translation(double x, double y, double z) { return Transform(Eigen::Translation3d(x, y, z)); }
Transform scaling(const Eigen::Vector3d& axes) {
  Transform m = Transform::Identity();
  m.linear() = axes.asDiagonal();
  return m;
}

// One vertex bound to joints 0 and 1 with weights 1 - w1 and w1.
SkinnedMesh one_vertex(const Eigen::Vector3f& position, const Eigen::Vector3f& normal, float w1) {
  SkinnedMesh mesh;
  mesh.name = "vertex";
  mesh.positions = {position};
  mesh.normals = {normal};
  mesh.influences_per_vertex = 2;
  mesh.joints = {0, 1};
  mesh.weights = {1.0f - w1, w1};
  mesh.inverse_bind.assign(2, Transform::Identity());
  std::vector<std::string> warnings;
  EXPECT_EQ(validate_skinned_mesh(mesh, warnings), std::nullopt);
  return mesh;
}

class SkinningMethods : public ::testing::TestWithParam<Implementation> {
 protected:
  // Relative to the size of the result: what double rounding leaves, and what the float job must meet.
  double tolerance() const { return GetParam() == Implementation::Reference ? 1e-12 : 1e-5; }

  Skinned skin(SkinningMethod method, const SkinnedMesh& mesh, std::span<const Transform> matrices) const {
    return testing::skin(GetParam(), method, mesh, matrices);
  }
  void expect_vertex(SkinningMethod method, const SkinnedMesh& mesh, std::span<const Transform> matrices,
                     const Eigen::Vector3d& position, const Eigen::Vector3d& normal) const {
    const Skinned out = skin(method, mesh, matrices);
    EXPECT_LT((out.positions[0] - position).norm(), tolerance()) << out.positions[0].transpose();
    EXPECT_LT((out.normals[0] - normal).norm(), tolerance()) << out.normals[0].transpose();
  }
};

INSTANTIATE_TEST_SUITE_P(, SkinningMethods, ::testing::Values(Implementation::Reference, Implementation::Fast),
                         [](const auto& test) {
                           return test.param == Implementation::Reference ? "Reference" : "Fast";
                         });

const Eigen::Vector3d kZ = Eigen::Vector3d::UnitZ();

TEST_P(SkinningMethods, LinearBlendKnownAnswers) {
  // Halfway to a quarter turn: the point moves along the chord, not the arc; the normal follows the inverse
  // transpose of 0.5 (I + Rz90), a 45 degree turn scaled in xy.
  const std::vector<Transform> quarter_turn = {Transform::Identity(), rotation(90, kZ)};
  const double h = std::sqrt(0.5);
  expect_vertex(SkinningMethod::Linear, one_vertex({1, 0, 0}, {1, 0, 0}, 0.5f), quarter_turn, {0.5, 0.5, 0}, {h, h, 0});
  const std::vector<Transform> shift = {Transform::Identity(), translation(4, 0, 0)};
  expect_vertex(SkinningMethod::Linear, one_vertex({0, 1, 0}, {0, 1, 0}, 0.25f), shift, {1, 1, 0}, {0, 1, 0});
  // A scale blends linearly: 0.5 (2 + 4) = 3.
  const std::vector<Transform> scales = {scaling(Eigen::Vector3d::Constant(2)), scaling(Eigen::Vector3d::Constant(4))};
  expect_vertex(SkinningMethod::Linear, one_vertex({1, 2, 3}, {0, 0, 1}, 0.5f), scales, {3, 6, 9}, {0, 0, 1});
}

TEST_P(SkinningMethods, DualQuaternionKnownAnswers) {
  // Halfway to a quarter turn is the eighth turn, on the arc.
  const std::vector<Transform> quarter_turn = {Transform::Identity(), rotation(90, kZ)};
  const double h = std::sqrt(0.5);
  expect_vertex(SkinningMethod::DualQuaternion, one_vertex({1, 0, 0}, {1, 0, 0}, 0.5f), quarter_turn, {h, h, 0},
                {h, h, 0});
  const std::vector<Transform> shift = {Transform::Identity(), translation(4, 0, 0)};
  expect_vertex(SkinningMethod::DualQuaternion, one_vertex({0, 1, 0}, {0, 1, 0}, 0.25f), shift, {1, 1, 0}, {0, 1, 0});
  // Rotation and translation blend as one screw motion: halfway to a quarter turn about the vertical line
  // through (1, 0, 0) is an eighth turn about that line.
  const Eigen::Vector3d pivot(1, 0, 0);
  const std::vector<Transform> about_pivot = {Transform::Identity(), rotation(90, kZ, pivot)};
  expect_vertex(SkinningMethod::DualQuaternion, one_vertex({0, 0, 0}, {0, 1, 0}, 0.5f), about_pivot,
                rotation(45, kZ, pivot) * Eigen::Vector3d::Zero(), {-h, h, 0});
  // +170 and -170 degrees are 20 degrees apart across 180: the blend takes that short way (the second
  // quaternion is flipped into the first one's hemisphere), not the 340 degrees through 0.
  const std::vector<Transform> across = {rotation(170, kZ), rotation(-170, kZ)};
  expect_vertex(SkinningMethod::DualQuaternion, one_vertex({1, 0, 0}, {0, 1, 0}, 0.5f), across, {-1, 0, 0}, {0, -1, 0});
  // Scale takes the linear phase: 0.5 (2 + 4) = 3, as Linear.
  const std::vector<Transform> scales = {scaling(Eigen::Vector3d::Constant(2)), scaling(Eigen::Vector3d::Constant(4))};
  expect_vertex(SkinningMethod::DualQuaternion, one_vertex({1, 2, 3}, {0, 0, 1}, 0.5f), scales, {3, 6, 9}, {0, 0, 1});
}

TEST_P(SkinningMethods, AgreeOnSingleInfluenceVertices) {
  const SkinnedMesh mesh = synthetic_skinned_mesh(101, 8, 1, 7);
  const std::vector<Transform> pose = random_rigid_transforms(8, 8);
  const Skinned linear = skin(SkinningMethod::Linear, mesh, pose);
  const Skinned dual = skin(SkinningMethod::DualQuaternion, mesh, pose);
  EXPECT_LT(testing::relative_error(dual.positions, linear.positions), tolerance());
  EXPECT_LT(testing::relative_error(dual.normals, linear.normals), tolerance());
}

TEST_P(SkinningMethods, TwoPhaseDualQuaternionEqualsLinearForOneInfluenceWithScaleAndShear) {
  const SkinnedMesh mesh = synthetic_skinned_mesh(101, 8, 1, 9);
  const std::vector<Transform> pose = testing::stretched_pose(8, 10);
  const Skinned linear = skin(SkinningMethod::Linear, mesh, pose);
  const Skinned dual = skin(SkinningMethod::DualQuaternion, mesh, pose);
  EXPECT_LT(testing::relative_error(dual.positions, linear.positions), tolerance());
  EXPECT_LT(testing::relative_error(dual.normals, linear.normals), tolerance());
}

// Area of the polygon that ring `ring` of the cylinder makes, seen along x.
double ring_area(const Skinned& out, int ring, int segments) {
  double twice = 0.0;
  for (int s = 0; s < segments; ++s) {
    const Eigen::Vector3d& a = out.positions[ring * segments + s];
    const Eigen::Vector3d& b = out.positions[ring * segments + (s + 1) % segments];
    twice += a.y() * b.z() - a.z() * b.y();
  }
  return std::abs(twice) / 2;
}

TEST_P(SkinningMethods, DualQuaternionsKeepTheCrossSectionOfATwistedCylinderThatLinearBlendCollapses) {
  constexpr int kRings = 21, kSegments = 32, kMiddle = 10;  // the middle ring at x = 1, weights 0.5 and 0.5
  SkinnedMesh mesh = testing::two_bone_cylinder(kRings, kSegments);
  std::vector<std::string> warnings;
  ASSERT_EQ(validate_skinned_mesh(mesh, warnings), std::nullopt);
  const double rest = kSegments / 2.0 * std::sin(2 * kPi / kSegments);
  for (double twist : {90.0, 180.0}) {
    SCOPED_TRACE(twist);
    // Joint 1 turned about the bone axis (x) at its own origin, x = 1.
    const std::vector<Transform> model = {Transform::Identity(),
                                          translation(1, 0, 0) * rotation(twist, Eigen::Vector3d::UnitX())};
    std::vector<Transform> matrices(2);
    ASSERT_TRUE((SkinningMatricesJob{model, mesh.inverse_bind, matrices}.run()));
    const double linear = ring_area(skin(SkinningMethod::Linear, mesh, matrices), kMiddle, kSegments);
    const double dual = ring_area(skin(SkinningMethod::DualQuaternion, mesh, matrices), kMiddle, kSegments);
    // Linear: the middle ring is 0.5 (p + R p): scaled by cos(twist / 2) in the cross-section.
    EXPECT_NEAR(linear / rest, std::pow(std::cos(twist / 2 * kDegreesToRadians), 2), 1e-5);
    EXPECT_NEAR(dual / rest, 1.0, 1e-5);
    EXPECT_GT(dual, 0.95 * rest);
    if (twist == 180.0) {
      EXPECT_LT(linear, 0.5 * rest);
    }
  }
}

TEST_P(SkinningMethods, NormalsTurnWithTheWholeMesh) {
  SkinnedMesh mesh = synthetic_skinned_mesh(200, 3, 3, 11);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    // Weights that sum to 1 exactly in float, so that the reference is exact too.
    mesh.joints[3 * v] = 0, mesh.joints[3 * v + 1] = 1, mesh.joints[3 * v + 2] = 2;
    mesh.weights[3 * v] = 0.5f, mesh.weights[3 * v + 1] = 0.25f, mesh.weights[3 * v + 2] = 0.25f;
  }
  const Transform turn = translation(1, -2, 3) * rotation(30, Eigen::Vector3d(1, 0, 0)) *
                         rotation(-45, Eigen::Vector3d(0, 1, 0)) * rotation(60, Eigen::Vector3d(0, 0, 1));
  const std::vector<Transform> pose(3, turn);
  for (SkinningMethod method : {SkinningMethod::Linear, SkinningMethod::DualQuaternion}) {
    const Skinned out = skin(method, mesh, pose);
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      const Eigen::Vector3d n = mesh.normals[v].cast<double>().normalized();
      EXPECT_LT((out.positions[v] - turn * mesh.positions[v].cast<double>()).norm(), 4 * tolerance());
      EXPECT_LT((out.normals[v] - turn.linear() * n).norm(), tolerance());
      EXPECT_NEAR(out.normals[v].norm(), 1.0, tolerance());
    }
  }
}

TEST_P(SkinningMethods, NonUniformScaleGivesTheEllipsoidItsNormals) {
  SkinnedMesh mesh = testing::icosphere(3);
  mesh.normals = mesh.positions;  // the unit sphere's exact normals
  const Eigen::Vector3d axes(2.0, 1.0, 0.5);
  const Transform stretch = translation(1, 2, 3) * scaling(axes);
  for (SkinningMethod method : {SkinningMethod::Linear, SkinningMethod::DualQuaternion}) {
    const Skinned out = skin(method, mesh, std::vector<Transform>{stretch});
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      // On x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 the normal is (x/a^2, y/b^2, z/c^2): for x = a p, p / a.
      const Eigen::Vector3d p = mesh.positions[v].cast<double>();
      EXPECT_LT((out.positions[v] - stretch * p).norm(), 4 * tolerance());
      EXPECT_LT((out.normals[v] - p.cwiseQuotient(axes).normalized()).norm(), tolerance());
    }
  }
}

}  // namespace
}  // namespace marionette
