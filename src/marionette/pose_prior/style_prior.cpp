#include "marionette/pose_prior/style_prior.hpp"

#include <stdexcept>

namespace marionette {

StylePrior::StylePrior(const Skeleton& skeleton, const Pose& reference, const HumanoidMap* map,
                       std::span<const WeightedPosePrior> priors)
    : skeleton_(&skeleton) {
  if (priors.empty()) throw std::invalid_argument("a style prior needs at least one pose prior");
  for (const WeightedPosePrior& p : priors) {
    if (p.prior == nullptr || !(p.weight >= 0.0))
      throw std::invalid_argument("a pose prior's weight must be 0 or more");
    PoseFeatureBinding binding = bind_pose_features(p.prior->layout, skeleton, reference, map);
    BoundPoseModel model(*p.prior, binding.present);
    const int offset = latent_size_;
    latent_size_ += model.latent_dimensions();
    parts_.push_back({std::move(binding), std::move(model), p.weight, offset});
  }
}

std::unique_ptr<StylePrior> make_style_prior(const Skeleton& skeleton, const Clip* clip,
                                             std::span<const WeightedPosePrior> priors) {
  const HumanoidReference reference = find_humanoid_reference(skeleton, clip, std::nullopt);
  return std::make_unique<StylePrior>(skeleton, reference.pose, &reference.detection.map, priors);
}

bool StylePrior::covers(int joint) const {
  for (const Part& part : parts_)
    if (part.weight > 0.0 && part.binding.covers(joint)) return true;
  return false;
}

void StylePrior::start_latent(const Pose& pose, Eigen::VectorXd& latent) const {
  latent.resize(latent_size_);
  for (const Part& part : parts_) {
    if (part.model.latent_dimensions() == 0) continue;
    pose_features(part.binding, pose, features_);
    latent.segment(part.latent_offset, part.model.latent_dimensions()) = part.model.start_latent(features_);
  }
}

double StylePrior::evaluate(const Pose& pose, const Eigen::VectorXd& latent, Eigen::VectorXd* gradient,
                            Eigen::MatrixXd* hessian) const {
  const Eigen::Index pose_variables = 3 * static_cast<Eigen::Index>(skeleton_->joint_count()) + 3;
  const Eigen::Index variables = pose_variables + latent_size_;
  const bool derivatives = gradient != nullptr || hessian != nullptr;
  if (gradient != nullptr) gradient->setZero(variables);
  if (hessian != nullptr) hessian->setZero(variables, variables);
  double value = 0.0;
  for (const Part& part : parts_) {
    if (part.weight == 0.0) continue;
    const Eigen::Index q = part.model.latent_dimensions(), d = part.model.dimensions();
    pose_features(part.binding, pose, features_);
    latent_part_ = latent.segment(part.latent_offset, q);
    value += part.weight * part.model.negative_log_likelihood(features_, latent_part_,
                                                              derivatives ? &model_gradient_ : nullptr,
                                                              derivatives ? &model_hessian_ : nullptr);
    if (!derivatives) continue;
    pose_feature_jacobian(part.binding, pose, features_, blocks_);
    const Eigen::Index latent_column = pose_variables + part.latent_offset;
    const double w = part.weight;
    for (const FeatureJacobianBlock& g : blocks_) {
      const Eigen::MatrixXd gradient_g = g.values.transpose() * model_gradient_.segment(g.row, g.rows);
      const Eigen::MatrixXd cross =
          q > 0 ? Eigen::MatrixXd(g.values.transpose() * model_hessian_.block(g.row, d, g.rows, q)) : Eigen::MatrixXd();
      for (std::size_t a = 0; a < g.variable_blocks.size(); ++a) {
        const Eigen::Index column = 3 * static_cast<Eigen::Index>(g.variable_blocks[a]);
        const auto ra = static_cast<Eigen::Index>(3 * a);
        if (gradient != nullptr) gradient->segment<3>(column) += w * gradient_g.block<3, 1>(ra, 0);
        if (hessian != nullptr && q > 0) {
          hessian->block(column, latent_column, 3, q) += w * cross.middleRows(ra, 3);
          hessian->block(latent_column, column, q, 3) += w * cross.middleRows(ra, 3).transpose();
        }
      }
      if (hessian == nullptr) continue;
      for (const FeatureJacobianBlock& h : blocks_) {
        // Most blocks are one joint's 3 x 3: fixed-size products, no allocation.
        if (g.variable_blocks.size() == 1 && h.variable_blocks.size() == 1 && g.rows == 3 && h.rows == 3) {
          const Eigen::Matrix3d bg = g.values, bh = h.values;
          hessian->block<3, 3>(3 * static_cast<Eigen::Index>(g.variable_blocks[0]),
                               3 * static_cast<Eigen::Index>(h.variable_blocks[0])) +=
              w * bg.transpose() * model_hessian_.block<3, 3>(g.row, h.row) * bh;
          continue;
        }
        const Eigen::MatrixXd product =
            g.values.transpose() * model_hessian_.block(g.row, h.row, g.rows, h.rows) * h.values;
        for (std::size_t a = 0; a < g.variable_blocks.size(); ++a)
          for (std::size_t b = 0; b < h.variable_blocks.size(); ++b)
            hessian->block<3, 3>(3 * static_cast<Eigen::Index>(g.variable_blocks[a]),
                                 3 * static_cast<Eigen::Index>(h.variable_blocks[b])) +=
                w * product.block<3, 3>(static_cast<Eigen::Index>(3 * a), static_cast<Eigen::Index>(3 * b));
      }
    }
    if (q > 0) {
      if (gradient != nullptr) gradient->segment(latent_column, q) += w * model_gradient_.tail(q);
      if (hessian != nullptr)
        hessian->block(latent_column, latent_column, q, q) += w * model_hessian_.bottomRightCorner(q, q);
    }
  }
  return value;
}

}  // namespace marionette
