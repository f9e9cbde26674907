#pragma once
// Learning a pose prior from the features of training poses (one row per frame).
//  - PCA: the sample mean and covariance's eigenvectors; k components (by default as many as hold 99% of the
//    variance) and the mean of the other eigenvalues as the residual variance.
//  - GPLVM: outputs scaled by 1 / their deviation (at least kMinimumDeviation, so near-constant dimensions
//    do not dominate); an active set of M poses spread over the data by farthest-point sampling; latent points
//    initialised by PCA of the active set (unit variance); then the latent points and the kernel's log
//    parameters learned together by L-BFGS-B (LBFGSpp) on the GP's negative log-likelihood
//      D/2 ln|K| + 1/2 tr(K^-1 Y' Y'^T) + 1/2 sum |x_i|^2 + ln a + ln g - ln s^2,
//    the last three the paper's weak priors on the kernel parameters, which are kept within [e^-9, e^5]
//    (the noise variance at least PosePriorOptions::minimum_noise). With GplvmParts::Limbs, each body part of
//    the layout (PoseFeatureJoint::part) is learned so, apart from the others, on its own features.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "marionette/animation/clip.hpp"
#include "marionette/pose_prior/pose_prior.hpp"

namespace marionette {

enum class PoseModelKind { Pca, Gplvm };
// The GPLVM's parts: one over every feature, or one per body part (legs with the hips, torso, each arm).
enum class GplvmParts { Whole, Limbs };

struct PosePriorOptions {
  PoseModelKind kind = PoseModelKind::Gplvm;
  int components = 0;  // PCA: 0 = enough for kPcaVarianceHeld of the variance
  int latent = 3;      // GPLVM: latent dimensions, 1 to 6
  // GPLVM: the parts, their active set size (at most the frames) and the noise variance's floor, on outputs of
  // unit deviation. Learned freely, the noise falls to what fits the active poses (1e-3 to 1e-2 on a Bandai
  // style), and the -log p of a held-out walk, further off the 3-D manifold than that, holds the body to the
  // nearest training poses. Chosen on the Bandai validation folds (walk_001 held out, with and without
  // walk_002 in training; never the README's walk_002): one GPLVM at 300 poses and a floor of 0.6 (among 1e-3
  // to 1) erred 1.05 and 1.22 cm; parts at 300 and 0.6 1.57 cm; parts at 300 and 1.0 0.97 and 1.15 cm; parts
  // at 150 and 1.0 1.10 and 1.01 cm, as good on average, but a style's own prior lost to another's 5 times in
  // 30 at 150 and once at 300.
  GplvmParts parts = GplvmParts::Limbs;
  int active = 300;  // per part
  double minimum_noise = 1.0;
  int iterations = 200;
  double fps = 30.0;  // the rate clips are sampled at
  std::string style;
  std::string skeleton;
};

inline constexpr double kMinimumDeviation = 0.02;
// PCA's default components hold this share of the variance: the Bandai styles' 99% (16 to 28 components of 64)
// fitted held-out walks a little better than 95% (8 to 16) and told a style from another more often.
inline constexpr double kPcaVarianceHeld = 0.99;

// The poses of a clip at `fps` from its start to its end (every frame at the clip's own rate for BVH).
std::vector<Pose> clip_poses(const Skeleton& skeleton, const Clip& clip, double fps);

// Called as learning goes: step done, steps in all (over every GPLVM part), the objective (the part's).
using PriorProgress = std::function<void(int step, int steps, double objective)>;

// Throws std::invalid_argument for options out of range or fewer than 2 frames (GPLVM: more frames than latent
// dimensions + 1).
PosePrior learn_pose_prior(const PoseFeatureLayout& layout, const Eigen::MatrixXd& features,
                           const PosePriorOptions& options, const PriorProgress& progress = {});

// A prior learned from clips on one rig: the first clip's skeleton, reference pose (find_humanoid_reference)
// and humanoid map make the layout; every clip must have that skeleton's joints, by name and in order. Throws
// std::invalid_argument (the message lists the missing roles of a skeleton that is not humanoid enough).
struct TrainingClip {
  std::string name;
  const Skeleton* skeleton = nullptr;
  const Clip* clip = nullptr;
};
PosePrior learn_pose_prior_from_clips(std::span<const TrainingClip> clips, const PosePriorOptions& options,
                                      const PriorProgress& progress = {});

// The GPLVM's training objective and its gradient over [latent (M x q, row-major), ln a, ln g, ln b, ln s^2],
// for tests and for learn_pose_prior.
double gplvm_training_objective(const Eigen::MatrixXd& outputs, int latent_dimensions, const Eigen::VectorXd& variables,
                                Eigen::VectorXd* gradient);

}  // namespace marionette
