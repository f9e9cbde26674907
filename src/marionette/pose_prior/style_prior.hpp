#pragma once
// Style-based IK's prior: one learned pose prior, or a blend of two (styles interpolated by a slider), bound to
// the skeleton being solved, as the IkPosePrior the IK solver takes:
//   -log p = sum_k weight_k (-log p_k(features_k(pose), latent_k)),
// each prior with its own features (its own binding) and latent point; the chain rule through the features'
// sparse Jacobian gives the gradient and Gauss-Newton Hessian over the solver's variables.
// Not thread-safe: evaluate() reuses buffers.
#include <memory>
#include <span>
#include <vector>

#include "marionette/animation/clip.hpp"
#include "marionette/ik/ik_pose_prior.hpp"
#include "marionette/pose_prior/pose_features.hpp"
#include "marionette/pose_prior/pose_prior.hpp"

namespace marionette {

struct WeightedPosePrior {
  const PosePrior* prior = nullptr;
  double weight = 1.0;
};

class StylePrior final : public IkPosePrior {
 public:
  // `reference` and `map`: the skeleton's reference pose and humanoid map, used where the priors' joints are
  // found by role rather than by name (another rig). Throws std::invalid_argument where a prior cannot bind.
  StylePrior(const Skeleton& skeleton, const Pose& reference, const HumanoidMap* map,
             std::span<const WeightedPosePrior> priors);

  bool covers(int joint) const override;
  int latent_dimensions() const override { return latent_size_; }
  void start_latent(const Pose& pose, Eigen::VectorXd& latent) const override;
  double evaluate(const Pose& pose, const Eigen::VectorXd& latent, Eigen::VectorXd* gradient,
                  Eigen::MatrixXd* hessian) const override;

 private:
  struct Part {
    PoseFeatureBinding binding;
    BoundPoseModel model;
    double weight;
    int latent_offset;
  };
  const Skeleton* skeleton_;
  std::vector<Part> parts_;
  int latent_size_ = 0;
  mutable Eigen::VectorXd features_, latent_part_, model_gradient_;
  mutable Eigen::MatrixXd model_hessian_;
  mutable std::vector<FeatureJacobianBlock> blocks_;
};

// The priors bound to a character's skeleton with the reference pose and humanoid map find_humanoid_reference
// finds from its first clip (`clip`, or null). Throws std::invalid_argument as the constructor does.
std::unique_ptr<StylePrior> make_style_prior(const Skeleton& skeleton, const Clip* clip,
                                             std::span<const WeightedPosePrior> priors);

}  // namespace marionette
