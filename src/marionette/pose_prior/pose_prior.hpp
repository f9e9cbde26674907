#pragma once
// Pose priors: models of likely poses learned from motion capture, over the features of pose_features.hpp.
//  - Gaussian (probabilistic PCA): mean, k principal directions with their variances, and an isotropic
//    residual variance for the rest: -log p(y) = 1/2 (y - m)^T S^-1 (y - m) + const.
//  - Scaled GPLVM (Grochow, Martin, Hertzmann, Popovic 2004): each pose y comes from a latent point x (2 or 3
//    numbers) through a Gaussian process with kernel k(x, x') = a exp(-g/2 |x - x'|^2) + b + d(x, x') s^2
//    over an active set of poses. Outputs are scaled per dimension, y' = c o (y - m). At a new pose,
//      -log p(y, x) = |y' - f(x)|^2 / (2 v(x)) + D/2 ln v(x) + 1/2 |x|^2,
//    f(x) = Y'^T K^-1 k(x) the predicted pose and v(x) = k(x, x) - k(x)^T K^-1 k(x) its variance, so poses far
//    from the training data cost more the further they are, and the latent point is found with the pose.
//    By default one GPLVM per body part (legs with the hips, torso, each arm; a product of independent part
//    models, the simplest form of Lawrence and Moore's hierarchical GPLVM), each with its own active set,
//    kernel and latent point: -log p is the sum over the parts, and an arm far from every training pose raises
//    its own part's variance, not the legs'.
#include <span>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "marionette/pose_prior/pose_features.hpp"

namespace marionette {

struct GaussianPoseModel {
  Eigen::VectorXd mean;
  Eigen::MatrixXd components;  // D x k, orthonormal columns
  Eigen::VectorXd variances;   // k, along the components
  double residual_variance = 1.0;
};

struct GplvmKernel {
  double rbf_variance = 1.0;     // a
  double inverse_width = 1.0;    // g
  double bias = 0.1;             // b
  double noise_variance = 0.01;  // s^2
  double operator()(const Eigen::VectorXd& x, const Eigen::VectorXd& y) const;
};

// One GPLVM over some of the layout's feature dimensions.
struct GplvmPart {
  std::string name;              // a BodyPart's name, or "body" for a model of every feature
  std::vector<int> features;     // the layout's feature dimensions it models, ascending
  Eigen::VectorXd mean, scales;  // y' = scales o (y - mean), per feature of the part
  Eigen::MatrixXd latent;        // M x q: the active set's latent points
  Eigen::MatrixXd outputs;       // M x D_part: the active set's scaled poses y'
  GplvmKernel kernel;
};

// Independent parts whose features partition the layout's.
struct GplvmPoseModel {
  std::vector<GplvmPart> parts;

  Eigen::VectorXd mean(int dimensions) const;  // the parts' means, in the layout's order
  int latent_dimensions() const;               // over all parts
};

struct PosePrior {
  std::string style;     // what it was learned from ("normal", "old", ...), or empty
  std::string skeleton;  // the training rig's root joint name, for messages
  int training_frames = 0;
  PoseFeatureLayout layout;
  std::variant<GaussianPoseModel, GplvmPoseModel> model;

  int latent_dimensions() const;
  const char* kind() const;  // "pca" or "gplvm"
};

// A prior restricted to the feature dimensions a binding computes (the marginal of the others), with what its
// negative log-likelihood needs precomputed.
class BoundPoseModel {
 public:
  BoundPoseModel(const PosePrior& prior, std::span<const int> present);

  int dimensions() const { return dimensions_; }
  int latent_dimensions() const { return latent_size_; }
  // Per GPLVM part, the latent point of its active pose nearest to `features` (none for the Gaussian).
  Eigen::VectorXd start_latent(const Eigen::VectorXd& features) const;
  // -log p(features, latent) up to a constant; gradient and Gauss-Newton Hessian over [features, latent].
  double negative_log_likelihood(const Eigen::VectorXd& features, const Eigen::VectorXd& latent,
                                 Eigen::VectorXd* gradient, Eigen::MatrixXd* hessian) const;

 private:
  // A GPLVM part bound to the present features it models (parts with none are left out).
  struct Part {
    std::vector<int> rows;  // its features' places in the bound feature vector
    Eigen::Index latent_offset = 0;
    Eigen::VectorXd mean, scales;
    Eigen::MatrixXd latent, outputs, weights;  // weights = K^-1 Y'
    // K^-1 = (I - U diag(shrink) U^T) / s^2 over the noise-free kernel's leading eigenvectors U (see the .cpp).
    Eigen::MatrixXd basis;
    Eigen::VectorXd shrink;
    GplvmKernel kernel;
  };
  int dimensions_ = 0, latent_size_ = 0;
  bool gplvm_ = false;
  Eigen::VectorXd mean_;       // Gaussian
  Eigen::MatrixXd precision_;  // Gaussian: the marginal's inverse covariance
  std::vector<Part> parts_;
};

}  // namespace marionette
