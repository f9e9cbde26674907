#include "marionette/pose_prior/learn_pose_prior.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <LBFGSB.h>
#include <fmt/format.h>

namespace marionette {
namespace {

constexpr double kLowestLogParameter = -9.0, kHighestLogParameter = 5.0;

GaussianPoseModel learn_pca(const Eigen::MatrixXd& y, int components) {
  GaussianPoseModel m;
  const Eigen::Index n = y.rows(), d = y.cols();
  m.mean = y.colwise().mean().transpose();
  const Eigen::MatrixXd centred = y.rowwise() - m.mean.transpose();
  const Eigen::MatrixXd covariance = centred.transpose() * centred / static_cast<double>(n - 1);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(covariance);
  // Eigen sorts ascending; the model keeps the largest first.
  const Eigen::VectorXd values = eigen.eigenvalues().reverse().cwiseMax(1e-10);
  const Eigen::MatrixXd vectors = eigen.eigenvectors().rowwise().reverse();
  Eigen::Index k = components;
  if (k <= 0) {
    const double total = values.sum();
    double held = 0.0;
    for (k = 0; k < d - 1 && held < kPcaVarianceHeld * total; ++k) held += values(k);
  }
  k = std::clamp<Eigen::Index>(k, 1, std::max<Eigen::Index>(d - 1, 1));
  m.components = vectors.leftCols(k);
  m.variances = values.head(k);
  m.residual_variance = k < d ? std::max(values.tail(d - k).mean(), 1e-8) : 1e-8;
  return m;
}

// Farthest-point sampling: each next pose the one farthest from those chosen, from the one nearest the mean.
std::vector<Eigen::Index> spread_subset(const Eigen::MatrixXd& y, Eigen::Index count) {
  const Eigen::Index n = y.rows();
  std::vector<Eigen::Index> chosen;
  Eigen::VectorXd nearest = (y.rowwise() - y.colwise().mean()).rowwise().squaredNorm();
  Eigen::Index next = 0;
  nearest.minCoeff(&next);
  nearest.setConstant(std::numeric_limits<double>::infinity());
  while (static_cast<Eigen::Index>(chosen.size()) < count) {
    chosen.push_back(next);
    nearest = nearest.cwiseMin((y.rowwise() - y.row(next)).rowwise().squaredNorm());
    nearest.maxCoeff(&next);
    if (!(nearest(next) > 0.0) && static_cast<Eigen::Index>(chosen.size()) < n) {
      // Duplicates only from here on: the rest in order.
      for (Eigen::Index i = 0; i < n && static_cast<Eigen::Index>(chosen.size()) < count; ++i)
        if (std::find(chosen.begin(), chosen.end(), i) == chosen.end()) chosen.push_back(i);
    }
  }
  return chosen;
}

// One GPLVM on `features` (a part's columns); `progress` gets the step and the objective.
GplvmPart learn_gplvm_part(const Eigen::MatrixXd& features, const PosePriorOptions& options,
                           const std::function<void(int step, double objective)>& progress) {
  const int q = options.latent;
  GplvmPart m;
  m.mean = features.colwise().mean().transpose();
  const Eigen::MatrixXd centred = features.rowwise() - m.mean.transpose();
  const Eigen::VectorXd deviation =
      (centred.colwise().squaredNorm() / static_cast<double>(features.rows() - 1)).cwiseSqrt().transpose();
  m.scales = deviation.cwiseMax(kMinimumDeviation).cwiseInverse();
  const Eigen::MatrixXd scaled = centred * m.scales.asDiagonal();
  const Eigen::Index count = std::min<Eigen::Index>(options.active, features.rows());
  const std::vector<Eigen::Index> subset = spread_subset(scaled, count);
  m.outputs.resize(count, scaled.cols());
  for (Eigen::Index i = 0; i < count; ++i) m.outputs.row(i) = scaled.row(subset[static_cast<std::size_t>(i)]);

  // Latent points from PCA of the active set, each dimension at unit variance.
  const Eigen::MatrixXd active_centred = m.outputs.rowwise() - m.outputs.colwise().mean();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(active_centred.transpose() * active_centred);
  const Eigen::MatrixXd directions = eigen.eigenvectors().rowwise().reverse().leftCols(q);
  Eigen::MatrixXd latent = active_centred * directions;
  for (Eigen::Index c = 0; c < q; ++c) {
    const double sd = std::sqrt(latent.col(c).squaredNorm() / static_cast<double>(count));
    if (sd > 0.0) latent.col(c) /= sd;
  }

  const Eigen::Index p = count * q;
  Eigen::VectorXd v(p + 4), lower(p + 4), upper(p + 4);
  for (Eigen::Index i = 0; i < count; ++i) v.segment(i * q, q) = latent.row(i).transpose();
  const double lowest_log_noise = std::log(options.minimum_noise);
  v.tail(4) << std::log(1.0), std::log(1.0), std::log(0.1), std::max(std::log(0.05), lowest_log_noise);
  lower.setConstant(-std::numeric_limits<double>::infinity());
  upper.setConstant(std::numeric_limits<double>::infinity());
  lower.tail(4).setConstant(kLowestLogParameter);
  lower(p + 3) = lowest_log_noise;
  upper.tail(4).setConstant(kHighestLogParameter);

  // The best point seen: the line search may throw after progress was made.
  Eigen::VectorXd best = v;
  double best_value = std::numeric_limits<double>::infinity();
  int evaluations = 0;
  const auto objective = [&](const Eigen::VectorXd& x, Eigen::VectorXd& gradient) {
    const double value = gplvm_training_objective(m.outputs, q, x, &gradient);
    if (value < best_value) {
      best_value = value;
      best = x;
    }
    ++evaluations;
    progress(std::min(evaluations, options.iterations), best_value);
    return value;
  };
  if (options.iterations > 0) {
    LBFGSpp::LBFGSBParam<double> param;
    param.max_iterations = options.iterations;
    param.epsilon = 1e-4;
    param.max_linesearch = 40;
    LBFGSpp::LBFGSBSolver<double> solver(param);
    double fx = 0.0;
    try {
      solver.minimize(objective, v, fx, lower, upper);
    } catch (const std::exception&) {
      // A line search that cannot go further: the best point so far stands.
    }
  } else {
    Eigen::VectorXd unused;
    best_value = gplvm_training_objective(m.outputs, q, v, &unused);
    best = v;
  }
  if (!std::isfinite(best_value)) throw std::invalid_argument("the GPLVM's kernel matrix is singular for these poses");
  m.latent.resize(count, q);
  for (Eigen::Index i = 0; i < count; ++i) m.latent.row(i) = best.segment(i * q, q).transpose();
  m.kernel.rbf_variance = std::exp(best(p));
  m.kernel.inverse_width = std::exp(best(p + 1));
  m.kernel.bias = std::exp(best(p + 2));
  m.kernel.noise_variance = std::exp(best(p + 3));
  return m;
}

}  // namespace

double gplvm_training_objective(const Eigen::MatrixXd& outputs, int latent_dimensions, const Eigen::VectorXd& v,
                                Eigen::VectorXd* gradient) {
  const Eigen::Index m = outputs.rows(), d = outputs.cols(), q = latent_dimensions;
  const auto x = [&](Eigen::Index i) { return v.segment(i * q, q); };
  const Eigen::Index p = m * q;
  const double a = std::exp(v(p)), g = std::exp(v(p + 1)), b = std::exp(v(p + 2)), s2 = std::exp(v(p + 3));
  Eigen::MatrixXd e(m, m), k(m, m);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j <= i; ++j) {
      e(i, j) = e(j, i) = std::exp(-0.5 * g * (x(i) - x(j)).squaredNorm());
      k(i, j) = k(j, i) = a * e(i, j) + b;
    }
  k.diagonal().array() += s2;
  const Eigen::LLT<Eigen::MatrixXd> llt(k);
  if (llt.info() != Eigen::Success) {
    if (gradient != nullptr) gradient->setZero(v.size());
    return std::numeric_limits<double>::infinity();
  }
  const Eigen::MatrixXd kinv_y = llt.solve(outputs);
  const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  const double value = 0.5 * static_cast<double>(d) * log_det + 0.5 * (outputs.array() * kinv_y.array()).sum() +
                       0.5 * v.head(p).squaredNorm() + v(p) + v(p + 1) - v(p + 3);
  if (gradient == nullptr) return value;

  // dL/dK = 1/2 (D K^-1 - K^-1 Y Y^T K^-1), symmetric.
  const Eigen::MatrixXd kinv = llt.solve(Eigen::MatrixXd::Identity(m, m));
  const Eigen::MatrixXd dk = 0.5 * (static_cast<double>(d) * kinv - kinv_y * kinv_y.transpose());
  gradient->resize(v.size());
  for (Eigen::Index i = 0; i < m; ++i) {
    Eigen::VectorXd gi = x(i);
    for (Eigen::Index j = 0; j < m; ++j) {
      if (j == i) continue;
      // K_ij = K_ji: both depend on x_i through -g a e_ij (x_i - x_j).
      gi += 2.0 * dk(i, j) * (-g * a * e(i, j)) * (x(i) - x(j));
    }
    gradient->segment(i * q, q) = gi;
  }
  double da = 0.0, dg = 0.0;
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < m; ++j) {
      da += dk(i, j) * a * e(i, j);
      dg += dk(i, j) * a * e(i, j) * (-0.5 * g * (x(i) - x(j)).squaredNorm());
    }
  (*gradient)(p) = da + 1.0;
  (*gradient)(p + 1) = dg + 1.0;
  (*gradient)(p + 2) = dk.sum() * b;
  (*gradient)(p + 3) = dk.trace() * s2 - 1.0;
  return value;
}

std::vector<Pose> clip_poses(const Skeleton& skeleton, const Clip& clip, double fps) {
  if (!(fps > 0.0)) throw std::invalid_argument("fps must be above 0");
  const ClipPlayer player(skeleton, clip);
  const double duration = player.duration();
  const auto count = static_cast<std::size_t>(std::floor(duration * fps + 1e-6)) + 1;
  std::vector<Pose> poses(count, Pose(skeleton.joint_count()));
  for (std::size_t i = 0; i < count; ++i) player.sample(static_cast<double>(i) / fps, WrapMode::Clamp, poses[i]);
  return poses;
}

PosePrior learn_pose_prior(const PoseFeatureLayout& layout, const Eigen::MatrixXd& features,
                           const PosePriorOptions& options, const PriorProgress& progress) {
  if (features.cols() != layout.dimensions())
    throw std::invalid_argument(
        fmt::format("expected {} features per pose, found {}", layout.dimensions(), features.cols()));
  if (features.rows() < 2) throw std::invalid_argument("a pose prior needs at least 2 poses");
  if (!features.allFinite()) throw std::invalid_argument("the training poses' features are not finite");
  if (options.iterations < 0) throw std::invalid_argument("iterations must be 0 or more");
  PosePrior prior;
  prior.style = options.style;
  prior.skeleton = options.skeleton;
  prior.training_frames = static_cast<int>(features.rows());
  prior.layout = layout;
  if (options.kind == PoseModelKind::Pca) {
    if (options.components < 0 || options.components >= features.cols())
      throw std::invalid_argument(fmt::format("components must be 0 (automatic) to {}", features.cols() - 1));
    prior.model = learn_pca(features, options.components);
    if (progress) progress(1, 1, 0.0);
    return prior;
  }
  const int q = options.latent;
  if (q < 1 || q > 6) throw std::invalid_argument("the latent dimensions must be 1 to 6");
  if (!(options.minimum_noise >= 1e-4 && options.minimum_noise <= 1.0))
    throw std::invalid_argument("the minimum noise variance must be 1e-4 to 1");
  if (options.active < q + 2)
    throw std::invalid_argument(fmt::format("the active set must hold at least {} poses", q + 2));
  if (features.rows() < q + 2) throw std::invalid_argument(fmt::format("a GPLVM needs at least {} poses", q + 2));

  GplvmPoseModel m;
  // The parts' features: every feature, or each body part's joints' (the hips' four with the legs).
  std::vector<std::pair<std::string, std::vector<int>>> groups;
  if (options.parts == GplvmParts::Whole) {
    groups.emplace_back("body", std::vector<int>(static_cast<std::size_t>(layout.dimensions())));
    std::iota(groups.back().second.begin(), groups.back().second.end(), 0);
  } else {
    for (int part = 0; part < kBodyPartCount; ++part) {
      std::vector<int> columns;
      for (std::size_t j = 0; j < layout.joints.size(); ++j)
        if (static_cast<int>(layout.joints[j].part) == part)
          for (int c = 0; c < 3; ++c) columns.push_back(PoseFeatureLayout::joint_feature(j, c));
      if (static_cast<BodyPart>(part) == BodyPart::Legs)
        for (int c = 0; c < PoseFeatureLayout::kHipsFeatures; ++c) columns.push_back(layout.hips_feature(c));
      if (!columns.empty()) groups.emplace_back(body_part_name(static_cast<BodyPart>(part)), std::move(columns));
    }
  }
  const int steps = options.iterations * static_cast<int>(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    Eigen::MatrixXd columns(features.rows(), static_cast<Eigen::Index>(groups[g].second.size()));
    for (std::size_t c = 0; c < groups[g].second.size(); ++c)
      columns.col(static_cast<Eigen::Index>(c)) = features.col(groups[g].second[c]);
    const int done = options.iterations * static_cast<int>(g);
    GplvmPart part = learn_gplvm_part(columns, options, [&](int step, double objective) {
      if (progress) progress(done + step, steps, objective);
    });
    part.name = groups[g].first;
    part.features = std::move(groups[g].second);
    m.parts.push_back(std::move(part));
  }
  prior.model = std::move(m);
  return prior;
}

PosePrior learn_pose_prior_from_clips(std::span<const TrainingClip> clips, const PosePriorOptions& options,
                                      const PriorProgress& progress) {
  if (clips.empty()) throw std::invalid_argument("a pose prior needs at least one clip");
  const Skeleton& rig = *clips.front().skeleton;
  const HumanoidReference reference = find_humanoid_reference(rig, clips.front().clip, std::nullopt);
  const std::vector<HumanoidRole> missing = reference.detection.map.missing_core_roles();
  if (!missing.empty()) {
    std::string roles;
    for (HumanoidRole r : missing) roles += std::string(roles.empty() ? "" : ", ") + std::string(humanoid_role_name(r));
    throw std::invalid_argument(
        fmt::format("{}: the skeleton is not humanoid enough for a pose prior: no {}", clips.front().name, roles));
  }
  std::vector<Pose> poses;
  for (const TrainingClip& c : clips) {
    bool same = c.skeleton->joint_count() == rig.joint_count();
    for (int j = 0; same && j < rig.joint_count(); ++j) same = c.skeleton->joint(j).name == rig.joint(j).name;
    if (!same)
      throw std::invalid_argument(fmt::format("{}: expected the skeleton of {} ({} joints), found another ({} joints)",
                                              c.name, clips.front().name, rig.joint_count(),
                                              c.skeleton->joint_count()));
    const std::vector<Pose> frames = clip_poses(*c.skeleton, *c.clip, options.fps);
    poses.insert(poses.end(), frames.begin(), frames.end());
  }
  if (poses.empty()) throw std::invalid_argument("a pose prior needs at least one frame");
  const Pose mean = training_mean_pose(rig, reference.detection.map.joint(HumanoidRole::Hips), poses, reference.pose);
  const PoseFeatureLayout layout = make_pose_feature_layout(rig, reference.pose, reference.detection.map, &mean);
  const PoseFeatureBinding binding = bind_pose_features(layout, rig, reference.pose, nullptr);
  PosePriorOptions named = options;
  if (named.skeleton.empty()) named.skeleton = rig.joint(0).name;
  return learn_pose_prior(layout, pose_feature_rows(binding, poses), named, progress);
}

}  // namespace marionette
