// MPJPE and PA-MPJPE: a prediction that is the truth moved by a similarity transform has no Procrustes-aligned
// error; a reflection is not undone; noise is measured as it is.
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "marionette/capture/pose_error.hpp"

namespace marionette {
namespace {

std::vector<Eigen::Vector3d> random_points(int n, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(u(random), u(random), u(random));
  return p;
}

TEST(PoseError, ProcrustesUndoesASimilarityTransform) {
  const std::vector<Eigen::Vector3d> truth = random_points(12, 1);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> predicted;
  for (const Eigen::Vector3d& p : truth) predicted.push_back(2.5 * (r * p) + Eigen::Vector3d(3, -1, 7));
  const SimilarityTransform t = procrustes_alignment(predicted, truth);
  EXPECT_NEAR(t.scale, 0.4, 1e-12);
  EXPECT_TRUE(t.rotation.isApprox(r.transpose(), 1e-12));
  EXPECT_NEAR(procrustes_aligned_mpjpe(predicted, truth), 0.0, 1e-12);
  EXPECT_GT(mean_per_joint_position_error(predicted, truth), 1.0);
}

TEST(PoseError, MeasuresNoiseAndKeepsMirrorImagesApart) {
  const std::vector<Eigen::Vector3d> truth = random_points(12, 2);
  std::vector<Eigen::Vector3d> shifted = truth, mirrored = truth;
  for (Eigen::Vector3d& p : shifted) p += Eigen::Vector3d(0.0, 0.0, 0.25);
  for (Eigen::Vector3d& p : mirrored) p.x() = -p.x();
  EXPECT_NEAR(mean_per_joint_position_error(shifted, truth), 0.25, 1e-12);
  EXPECT_NEAR(procrustes_aligned_mpjpe(shifted, truth), 0.0, 1e-12);
  // The best proper rotation cannot turn a mirror image back: the error stays.
  EXPECT_GT(procrustes_aligned_mpjpe(mirrored, truth), 0.1);
  const SimilarityTransform t = procrustes_alignment(mirrored, truth);
  EXPECT_NEAR(t.rotation.determinant(), 1.0, 1e-12);
  // Noise of a known size: the aligned error is at most the error before alignment.
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> noisy = truth;
  for (Eigen::Vector3d& p : noisy) p += Eigen::Vector3d(noise(random), noise(random), noise(random));
  EXPECT_LE(procrustes_aligned_mpjpe(noisy, truth), mean_per_joint_position_error(noisy, truth));
  EXPECT_GT(procrustes_aligned_mpjpe(noisy, truth), 0.005);
  EXPECT_THROW(procrustes_aligned_mpjpe(noisy, std::span(truth).first(3)), std::invalid_argument);
  EXPECT_THROW(mean_per_joint_position_error({}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace marionette
