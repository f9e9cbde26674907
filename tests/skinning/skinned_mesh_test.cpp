#include "marionette/skinning/skinned_mesh.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "skinning_fixtures.hpp"

namespace marionette {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Optional;

// Two vertices of a triangle-less mesh bound to a 4-joint skeleton, two influences each.
SkinnedMesh two_vertices() {
  SkinnedMesh mesh;
  mesh.name = "arm";
  mesh.positions = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0)};
  mesh.normals = {Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(0, 0, 1)};
  mesh.influences_per_vertex = 2;
  mesh.joints = {0, 1, 2, 3};
  mesh.weights = {0.5f, 0.5f, 0.25f, 0.75f};
  mesh.inverse_bind.assign(4, Transform::Identity());
  return mesh;
}

std::string validation_error(SkinnedMesh mesh) {
  std::vector<std::string> warnings;
  return validate_skinned_mesh(mesh, warnings).value_or("no error");
}

TEST(ValidateSkinnedMesh, LeavesAValidMeshAloneButSortsHeaviestFirst) {
  SkinnedMesh mesh = two_vertices();
  std::vector<std::string> warnings;
  ASSERT_EQ(validate_skinned_mesh(mesh, warnings), std::nullopt);
  EXPECT_TRUE(warnings.empty());
  EXPECT_THAT(mesh.joints, ElementsAre(0, 1, 3, 2));
  EXPECT_THAT(mesh.weights, ElementsAre(0.5f, 0.5f, 0.75f, 0.25f));
}

TEST(ValidateSkinnedMesh, RenormalisesWeightsWithOneWarning) {
  SkinnedMesh mesh = two_vertices();
  mesh.weights = {0.2f, 0.6f, 1.0f, 1.0f};
  std::vector<std::string> warnings;
  ASSERT_EQ(validate_skinned_mesh(mesh, warnings), std::nullopt);
  EXPECT_THAT(mesh.weights, ElementsAre(0.75f, 0.25f, 0.5f, 0.5f));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], AllOf(HasSubstr("mesh \"arm\""), HasSubstr("weights do not sum to 1 at 2 vertices"),
                                 HasSubstr("vertex 0"), HasSubstr("sum 0.8"), HasSubstr("renormalised")));
}

TEST(ValidateSkinnedMesh, ToleratesRoundingInTheSum) {
  SkinnedMesh mesh = two_vertices();
  mesh.weights = {0.5f, 0.5001f, 0.25f, 0.75f};
  std::vector<std::string> warnings;
  ASSERT_EQ(validate_skinned_mesh(mesh, warnings), std::nullopt);
  EXPECT_TRUE(warnings.empty());
  EXPECT_FLOAT_EQ(mesh.weights[0] + mesh.weights[1], 1.0f);
}

TEST(ValidateSkinnedMesh, AnUnusedSlotMayNameAnyJoint) {
  SkinnedMesh mesh = two_vertices();
  mesh.joints[1] = 999;
  mesh.weights = {1.0f, 0.0f, 0.25f, 0.75f};
  std::vector<std::string> warnings;
  ASSERT_EQ(validate_skinned_mesh(mesh, warnings), std::nullopt);
  EXPECT_THAT(mesh.joints, ElementsAre(0, 0, 3, 2));
}

TEST(ValidateSkinnedMesh, ErrorsNameTheMeshThePlaceAndTheValue) {
  SkinnedMesh mesh = two_vertices();
  mesh.joints[3] = 4;
  EXPECT_THAT(validation_error(mesh),
              AllOf(HasSubstr("mesh \"arm\""), HasSubstr("vertex 1"), HasSubstr("joint 4"), HasSubstr("4 joints")));
  mesh = two_vertices();
  mesh.positions[1].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THAT(validation_error(mesh), AllOf(HasSubstr("vertex 1"), HasSubstr("position (1, nan, 0)")));
  mesh = two_vertices();
  mesh.normals[0].x() = std::numeric_limits<float>::infinity();
  EXPECT_THAT(validation_error(mesh), AllOf(HasSubstr("vertex 0"), HasSubstr("normal (inf, 0, 1)")));
  mesh = two_vertices();
  mesh.weights[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THAT(validation_error(mesh), AllOf(HasSubstr("vertex 1"), HasSubstr("weight nan")));
  mesh = two_vertices();
  mesh.weights[2] = -0.5f;
  EXPECT_THAT(validation_error(mesh), AllOf(HasSubstr("vertex 1"), HasSubstr("weight -0.5")));
  mesh = two_vertices();
  mesh.weights[0] = mesh.weights[1] = 0.0f;
  EXPECT_THAT(validation_error(mesh), AllOf(HasSubstr("vertex 0"), HasSubstr("every weight is 0")));
  mesh = two_vertices();
  mesh.inverse_bind[2](1, 3) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(validation_error(mesh), HasSubstr("inverse bind matrix of joint 2 is not finite"));
  mesh = two_vertices();
  mesh.triangles = {{0, 1, 1}, {1, 0, 2}};
  EXPECT_THAT(validation_error(mesh),
              AllOf(HasSubstr("triangle 1"), HasSubstr("vertex index 2"), HasSubstr("vertex count 2")));
}

TEST(ValidateSkinnedMesh, RejectsArraysOfTheWrongSize) {
  SkinnedMesh mesh = two_vertices();
  mesh.weights.pop_back();
  EXPECT_THAT(validation_error(mesh), HasSubstr("3 weights for 2 vertices, expected 4"));
  mesh = two_vertices();
  mesh.uvs = {Eigen::Vector2f(0, 0)};
  EXPECT_THAT(validation_error(mesh), HasSubstr("1 uvs for 2 vertices"));
  mesh = two_vertices();
  mesh.influences_per_vertex = 17;
  EXPECT_THAT(validation_error(mesh), HasSubstr("17 influences per vertex, expected 1 to 16"));
  mesh = two_vertices();
  mesh.inverse_bind.clear();
  EXPECT_THAT(validation_error(mesh), HasSubstr("0 inverse bind matrices"));
}

TEST(ValidateSkinnedMesh, ComputesMissingNormalsAndReplacesZeroOnes) {
  SkinnedMesh mesh = testing::cube(false);
  const std::vector<Eigen::Vector3f> expected = area_weighted_normals(mesh.positions, mesh.triangles);
  std::vector<std::string> warnings;
  ASSERT_EQ(validate_skinned_mesh(mesh, warnings), std::nullopt);
  EXPECT_EQ(mesh.normals, expected);
  EXPECT_TRUE(warnings.empty());

  mesh.normals[3].setZero();
  mesh.normals[4] *= 3.0f;
  ASSERT_EQ(validate_skinned_mesh(mesh, warnings), std::nullopt);
  EXPECT_EQ(mesh.normals, expected);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], AllOf(HasSubstr("zero normal at 1 vertex"), HasSubstr("vertex 3: (0, 0, 0)")));
}

TEST(SetInfluences, PacksToTheLongestListAndDropsZeroWeights) {
  SkinnedMesh mesh = two_vertices();
  const std::vector<std::vector<Influence>> lists = {{{2, 1.0f}}, {{1, 0.0f}, {3, 0.4f}, {0, 0.6f}}};
  std::vector<std::string> warnings;
  ASSERT_EQ(set_influences(mesh, lists, warnings), std::nullopt);
  EXPECT_EQ(mesh.influences_per_vertex, 2);
  EXPECT_THAT(mesh.joints, ElementsAre(2, 0, 3, 0));
  EXPECT_THAT(mesh.weights, ElementsAre(1.0f, 0.0f, 0.4f, 0.6f));
  EXPECT_TRUE(warnings.empty());
}

TEST(SetInfluences, KeepsTwelveInfluences) {
  SkinnedMesh mesh = two_vertices();
  mesh.inverse_bind.assign(12, Transform::Identity());
  std::vector<std::vector<Influence>> lists(2);
  for (int j = 0; j < 12; ++j) lists[1].push_back({j, 1.0f / 12});
  lists[0] = {{5, 1.0f}};
  std::vector<std::string> warnings;
  ASSERT_EQ(set_influences(mesh, lists, warnings), std::nullopt);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(mesh.influences_per_vertex, 12);
  ASSERT_EQ(validate_skinned_mesh(mesh, warnings), std::nullopt);
  EXPECT_TRUE(warnings.empty());
  const auto joints = mesh.vertex_joints(1);
  EXPECT_THAT(std::vector<int>(joints.begin(), joints.end()), ElementsAre(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11));
}

TEST(SetInfluences, KeepsTheSixteenHeaviestWithAWarningAndValidationRenormalises) {
  SkinnedMesh mesh = two_vertices();
  mesh.inverse_bind.assign(20, Transform::Identity());
  std::vector<std::vector<Influence>> lists(2);
  for (int j = 0; j < 18; ++j) lists[1].push_back({j, static_cast<float>(j + 1)});
  lists[0] = {{5, 1.0f}};
  std::vector<std::string> warnings;
  ASSERT_EQ(set_influences(mesh, lists, warnings), std::nullopt);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], AllOf(HasSubstr("mesh \"arm\""), HasSubstr("more than 16 influences at 1 vertex"),
                                 HasSubstr("vertex 1: 18 influences"), HasSubstr("kept the 16 heaviest")));
  EXPECT_EQ(mesh.influences_per_vertex, 16);
  ASSERT_EQ(validate_skinned_mesh(mesh, warnings), std::nullopt);
  const auto joints = mesh.vertex_joints(1);
  EXPECT_THAT(std::vector<int>(joints.begin(), joints.end()),
              ElementsAre(17, 16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2));
  double sum = 0.0;
  for (float w : mesh.vertex_weights(1)) sum += w;
  EXPECT_NEAR(sum, 1.0, 1e-6);
  EXPECT_FLOAT_EQ(mesh.vertex_weights(1)[0], 18.0f / 168.0f);
  EXPECT_EQ(warnings.size(), 2u);  // and the renormalisation
}

TEST(SetInfluences, RejectsJointIndicesThatDoNotFitSixteenBits) {
  SkinnedMesh mesh = two_vertices();
  std::vector<std::string> warnings;
  const std::vector<std::vector<Influence>> lists = {{{70000, 1.0f}}, {{0, 1.0f}}};
  EXPECT_THAT(set_influences(mesh, lists, warnings), Optional(HasSubstr("joint index 70000 out of range")));
  EXPECT_THAT(set_influences(mesh, std::span(lists).first(1), warnings),
              Optional(HasSubstr("1 influence lists for 2 vertices")));
}

TEST(AreaWeightedNormals, FlatCubeHasFaceNormals) {
  const SkinnedMesh mesh = testing::cube(false);
  const auto normals = area_weighted_normals(mesh.positions, mesh.triangles);
  for (std::size_t v = 0; v < normals.size(); ++v) {
    // The face's axis is the coordinate that its four vertices share; the normal points away from the centre.
    const Eigen::Vector3f& p = mesh.positions[v];
    Eigen::Vector3f expected = Eigen::Vector3f::Zero();
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
      if (mesh.triangles[f][0] == v || mesh.triangles[f][1] == v || mesh.triangles[f][2] == v) {
        const auto& t = mesh.triangles[f];
        expected = (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
        break;
      }
    EXPECT_NEAR((normals[v] - expected.normalized()).norm(), 0.0f, 1e-6f) << v;
    EXPECT_GT(normals[v].dot(p - Eigen::Vector3f::Constant(0.5f)), 0.0f) << v;
    EXPECT_EQ(normals[v].cwiseAbs().maxCoeff(), 1.0f) << v;
  }
}

TEST(AreaWeightedNormals, SharedCubeCornersPointAlongTheDiagonal) {
  const SkinnedMesh mesh = testing::cube(true);
  ASSERT_EQ(mesh.vertex_count(), 14u);
  const auto normals = area_weighted_normals(mesh.positions, mesh.triangles);
  for (std::size_t v = 0; v < normals.size(); ++v) {
    const Eigen::Vector3f away = mesh.positions[v] - Eigen::Vector3f::Constant(0.5f);
    // Corners: (+-1, +-1, +-1) / sqrt 3. Face centres: the face's axis.
    EXPECT_NEAR((normals[v] - away.normalized()).norm(), 0.0f, 1e-6f) << v;
  }
}

TEST(AreaWeightedNormals, WeighsTrianglesByArea) {
  // Two triangles meeting at the origin at a right angle, one 8 times the area of the other.
  const std::vector<Eigen::Vector3f> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {0, 0, 4}};
  const std::vector<std::array<std::uint32_t, 3>> triangles = {{0, 1, 2}, {0, 4, 3}};
  const auto normals = area_weighted_normals(positions, triangles);
  EXPECT_NEAR((normals[0] - Eigen::Vector3f(0, 8, 1).normalized()).norm(), 0.0f, 1e-6f);
  EXPECT_EQ(normals[2], Eigen::Vector3f(0, 0, 1));
}

TEST(AreaWeightedNormals, SphereNormalsPointOutward) {
  const SkinnedMesh mesh = testing::icosphere(4);
  ASSERT_EQ(mesh.triangles.size(), 20u * 256u);
  const auto normals = area_weighted_normals(mesh.positions, mesh.triangles);
  double worst = 0.0;
  for (std::size_t v = 0; v < normals.size(); ++v) {
    EXPECT_NEAR(normals[v].norm(), 1.0f, 1e-6f);
    worst = std::max(worst, double{std::acos(std::min(1.0f, normals[v].dot(mesh.positions[v])))});
  }
  EXPECT_LT(worst, 0.01);  // radians: a tenth of the angle between neighbouring vertices (about 0.07)
}

TEST(AreaWeightedNormals, LonelyVerticesGetPlusZ) {
  const std::vector<Eigen::Vector3f> positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {5, 5, 5}};
  const std::vector<std::array<std::uint32_t, 3>> degenerate = {{0, 1, 2}};
  EXPECT_THAT(area_weighted_normals(positions, degenerate), ::testing::Each(Eigen::Vector3f(0, 0, 1)));
}

}  // namespace
}  // namespace marionette
