#include "marionette/capture/pose_error.hpp"

#include <stdexcept>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace marionette {
namespace {

void check(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b) {
  if (a.size() != b.size() || a.empty())
    throw std::invalid_argument("pose error: expected two equal, non-empty sets of joint positions");
}

}  // namespace

SimilarityTransform procrustes_alignment(std::span<const Eigen::Vector3d> from, std::span<const Eigen::Vector3d> to) {
  check(from, to);
  const double n = static_cast<double>(from.size());
  Eigen::Vector3d mean_from = Eigen::Vector3d::Zero(), mean_to = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    mean_from += from[i];
    mean_to += to[i];
  }
  mean_from /= n;
  mean_to /= n;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double spread = 0.0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Eigen::Vector3d a = from[i] - mean_from;
    covariance += (to[i] - mean_to) * a.transpose();
    spread += a.squaredNorm();
  }
  SimilarityTransform t;
  if (spread > 0.0) {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Vector3d sign = Eigen::Vector3d::Ones();
    // Umeyama's correction: the best proper rotation where the best orthogonal map would be a reflection.
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) sign(2) = -1.0;
    t.rotation = svd.matrixU() * sign.asDiagonal() * svd.matrixV().transpose();
    t.scale = svd.singularValues().dot(sign) / spread;
  }
  t.translation = mean_to - t.scale * (t.rotation * mean_from);
  return t;
}

double mean_per_joint_position_error(std::span<const Eigen::Vector3d> predicted,
                                     std::span<const Eigen::Vector3d> truth) {
  check(predicted, truth);
  double sum = 0.0;
  for (std::size_t i = 0; i < predicted.size(); ++i) sum += (predicted[i] - truth[i]).norm();
  return sum / static_cast<double>(predicted.size());
}

double procrustes_aligned_mpjpe(std::span<const Eigen::Vector3d> predicted, std::span<const Eigen::Vector3d> truth) {
  const SimilarityTransform t = procrustes_alignment(predicted, truth);
  double sum = 0.0;
  for (std::size_t i = 0; i < predicted.size(); ++i) sum += (t.apply(predicted[i]) - truth[i]).norm();
  return sum / static_cast<double>(predicted.size());
}

}  // namespace marionette
