#include "marionette/pose_prior/pose_prior.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/LU>

namespace marionette {
namespace {

Eigen::VectorXd select(const Eigen::VectorXd& v, std::span<const int> rows) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) out(static_cast<Eigen::Index>(i)) = v(rows[i]);
  return out;
}

}  // namespace

double GplvmKernel::operator()(const Eigen::VectorXd& x, const Eigen::VectorXd& y) const {
  return rbf_variance * std::exp(-0.5 * inverse_width * (x - y).squaredNorm()) + bias;
}

int PosePrior::latent_dimensions() const {
  const auto* gplvm = std::get_if<GplvmPoseModel>(&model);
  return gplvm == nullptr ? 0 : static_cast<int>(gplvm->latent.cols());
}

const char* PosePrior::kind() const { return std::holds_alternative<GplvmPoseModel>(model) ? "gplvm" : "pca"; }

BoundPoseModel::BoundPoseModel(const PosePrior& prior, std::span<const int> present) {
  if (const auto* gaussian = std::get_if<GaussianPoseModel>(&prior.model)) {
    const GaussianPoseModel& m = *gaussian;
    // S = U L U^T + r (I - U U^T); the marginal of the present rows is S's submatrix.
    const Eigen::Index d = m.mean.size();
    Eigen::MatrixXd covariance = m.residual_variance * Eigen::MatrixXd::Identity(d, d);
    covariance.noalias() +=
        m.components * (m.variances.array() - m.residual_variance).matrix().asDiagonal() * m.components.transpose();
    const auto n = static_cast<Eigen::Index>(present.size());
    Eigen::MatrixXd sub(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        sub(i, j) = covariance(present[static_cast<std::size_t>(i)], present[static_cast<std::size_t>(j)]);
    mean_ = select(m.mean, present);
    precision_ = sub.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
    return;
  }
  const GplvmPoseModel& m = std::get<GplvmPoseModel>(prior.model);
  gplvm_ = true;
  mean_ = select(m.mean, present);
  scales_ = select(m.scales, present);
  latent_ = m.latent;
  kernel_ = m.kernel;
  outputs_.resize(m.outputs.rows(), static_cast<Eigen::Index>(present.size()));
  for (std::size_t i = 0; i < present.size(); ++i)
    outputs_.col(static_cast<Eigen::Index>(i)) = m.outputs.col(present[i]);
  const Eigen::Index count = latent_.rows();
  Eigen::MatrixXd k(count, count);
  for (Eigen::Index i = 0; i < count; ++i)
    for (Eigen::Index j = 0; j < count; ++j)
      k(i, j) =
          kernel_(latent_.row(i).transpose(), latent_.row(j).transpose()) + (i == j ? kernel_.noise_variance : 0.0);
  const Eigen::LLT<Eigen::MatrixXd> llt(k);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("the GPLVM's kernel matrix is singular");
  kernel_inverse_ = llt.solve(Eigen::MatrixXd::Identity(count, count));
  weights_ = kernel_inverse_ * outputs_;
}

Eigen::VectorXd BoundPoseModel::start_latent(const Eigen::VectorXd& features) const {
  if (!gplvm_) return {};
  // The latent point of the active pose nearest in the scaled features (the GP's own cost would take M^2 work
  // per candidate).
  const Eigen::VectorXd scaled = scales_.cwiseProduct(features - mean_);
  Eigen::Index nearest = 0;
  (outputs_.rowwise() - scaled.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
  return latent_.row(nearest).transpose();
}

double BoundPoseModel::negative_log_likelihood(const Eigen::VectorXd& y, const Eigen::VectorXd& x,
                                               Eigen::VectorXd* gradient, Eigen::MatrixXd* hessian) const {
  const Eigen::Index d = mean_.size();
  if (!gplvm_) {
    const Eigen::VectorXd r = y - mean_;
    const Eigen::VectorXd pr = precision_ * r;
    if (gradient != nullptr) *gradient = pr;
    if (hessian != nullptr) *hessian = precision_;
    return 0.5 * r.dot(pr);
  }
  const Eigen::Index count = latent_.rows(), q = latent_.cols();
  Eigen::VectorXd k(count);
  for (Eigen::Index i = 0; i < count; ++i)
    k(i) =
        kernel_.rbf_variance * std::exp(-0.5 * kernel_.inverse_width * (x - latent_.row(i).transpose()).squaredNorm());
  const Eigen::VectorXd kb = k.array() + kernel_.bias;
  const Eigen::VectorXd alpha = kernel_inverse_ * kb;  // K^-1 k(x)
  const Eigen::VectorXd predicted = weights_.transpose() * kb;
  const double variance =
      std::max(kernel_.rbf_variance + kernel_.bias + kernel_.noise_variance - kb.dot(alpha), kernel_.noise_variance);
  const Eigen::VectorXd residual = scales_.cwiseProduct(y - mean_) - predicted;
  const double r2 = residual.squaredNorm();
  const double value = 0.5 * r2 / variance + 0.5 * static_cast<double>(d) * std::log(variance) + 0.5 * x.squaredNorm();
  if (gradient == nullptr && hessian == nullptr) return value;

  // dk/dx: row i is -g k_i (x - x_i)^T (the bias does not depend on x).
  Eigen::MatrixXd dk(count, q);
  for (Eigen::Index i = 0; i < count; ++i)
    dk.row(i) = -kernel_.inverse_width * k(i) * (x - latent_.row(i).transpose()).transpose();
  const Eigen::MatrixXd dpredicted = weights_.transpose() * dk;     // D x q
  const Eigen::VectorXd dvariance = -2.0 * dk.transpose() * alpha;  // q
  if (gradient != nullptr) {
    gradient->resize(d + q);
    gradient->head(d) = scales_.cwiseProduct(residual) / variance;
    gradient->tail(q) = -dpredicted.transpose() * residual / variance +
                        (0.5 * static_cast<double>(d) / variance - 0.5 * r2 / (variance * variance)) * dvariance + x;
  }
  if (hessian != nullptr) {
    // Gauss-Newton on r = (y' - f(x)) / sqrt(v) (v held) and on x itself.
    hessian->setZero(d + q, d + q);
    hessian->topLeftCorner(d, d).diagonal() = scales_.cwiseAbs2() / variance;
    hessian->topRightCorner(d, q) = scales_.asDiagonal() * dpredicted / -variance;
    hessian->bottomLeftCorner(q, d) = hessian->topRightCorner(d, q).transpose();
    hessian->bottomRightCorner(q, q) = dpredicted.transpose() * dpredicted / variance;
    hessian->bottomRightCorner(q, q).diagonal().array() += 1.0;
  }
  return value;
}

}  // namespace marionette
