#pragma once
// Pose estimation's error measures over matching joint positions (one predicted and one true point per joint):
// MPJPE, the mean distance, and PA-MPJPE, the mean distance after the prediction is moved onto the truth by the
// similarity transform (rotation, uniform scale, translation) that fits it best in the least-squares sense
// (Procrustes analysis, Umeyama 1991), as Human3.6M's protocol 2 measures it.
#include <span>

#include <Eigen/Core>

namespace marionette {

struct SimilarityTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // a proper rotation (no reflection)
  double scale = 1.0;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (rotation * p) + translation; }
};

// The similarity transform T minimising sum |T(from_i) - to_i|^2. Throws std::invalid_argument when the spans
// differ in size or are empty; points that are all the same give the translation alone.
SimilarityTransform procrustes_alignment(std::span<const Eigen::Vector3d> from, std::span<const Eigen::Vector3d> to);

// Mean |predicted_i - truth_i|, in the points' units. Throws as procrustes_alignment does.
double mean_per_joint_position_error(std::span<const Eigen::Vector3d> predicted,
                                     std::span<const Eigen::Vector3d> truth);
// The same after procrustes_alignment(predicted, truth).
double procrustes_aligned_mpjpe(std::span<const Eigen::Vector3d> predicted, std::span<const Eigen::Vector3d> truth);

}  // namespace marionette
