#include "marionette/pose_prior/pose_prior.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <fmt/format.h>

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

Eigen::VectorXd GplvmPoseModel::mean(int dimensions) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(dimensions);
  for (const GplvmPart& part : parts)
    for (std::size_t i = 0; i < part.features.size(); ++i)
      out(part.features[i]) = part.mean(static_cast<Eigen::Index>(i));
  return out;
}

int GplvmPoseModel::latent_dimensions() const {
  int q = 0;
  for (const GplvmPart& part : parts) q += static_cast<int>(part.latent.cols());
  return q;
}

int PosePrior::latent_dimensions() const {
  const auto* gplvm = std::get_if<GplvmPoseModel>(&model);
  return gplvm == nullptr ? 0 : gplvm->latent_dimensions();
}

const char* PosePrior::kind() const { return std::holds_alternative<GplvmPoseModel>(model) ? "gplvm" : "pca"; }

BoundPoseModel::BoundPoseModel(const PosePrior& prior, std::span<const int> present)
    : dimensions_(static_cast<int>(present.size())) {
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
  gplvm_ = true;
  for (const GplvmPart& source : std::get<GplvmPoseModel>(prior.model).parts) {
    // The part's features the binding computes: their places in the bound vector and in the part.
    Part part;
    std::vector<int> columns;
    for (std::size_t i = 0; i < source.features.size(); ++i) {
      const auto found = std::find(present.begin(), present.end(), source.features[i]);
      if (found == present.end()) continue;
      part.rows.push_back(static_cast<int>(found - present.begin()));
      columns.push_back(static_cast<int>(i));
    }
    if (part.rows.empty()) continue;
    part.mean = select(source.mean, columns);
    part.scales = select(source.scales, columns);
    part.latent = source.latent;
    part.kernel = source.kernel;
    part.outputs.resize(source.outputs.rows(), static_cast<Eigen::Index>(columns.size()));
    for (std::size_t i = 0; i < columns.size(); ++i)
      part.outputs.col(static_cast<Eigen::Index>(i)) = source.outputs.col(columns[i]);
    // K = K_f + s^2 I, K_f = U L U^T the noise-free kernel: K^-1 = U (L + s^2)^-1 U^T = (I - U D U^T) / s^2
    // with D = L / (L + s^2). The mean's weights use every eigenvector; the variance only those with L above
    // kVarianceEigenvalue s^2. A kernel column k(x) lies almost wholly along the leading ones (its part along
    // U is about L), so what is dropped moves the variance by about L^3 / s^4: under 1e-6 on the Bandai priors
    // checked (old and sad, 150 and 300 poses, variances 1 to 10), which keep 23 to 64 eigenvectors. The work
    // per evaluation falls from M^2 to 2 M r: a solve at 300 poses takes 1.5 ms instead of 2.7.
    constexpr double kVarianceEigenvalue = 1e-3;
    const Eigen::Index count = part.latent.rows();
    const double noise = part.kernel.noise_variance;
    Eigen::MatrixXd k(count, count);
    for (Eigen::Index i = 0; i < count; ++i)
      for (Eigen::Index j = 0; j < count; ++j)
        k(i, j) = part.kernel(part.latent.row(i).transpose(), part.latent.row(j).transpose());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(k);
    // Singular to working precision (or not finite): K's condition number above 1e12. The variance divides by s^2.
    if (eigen.info() != Eigen::Success || !(noise > 0.0) ||
        !(eigen.eigenvalues().minCoeff() + noise > 1e-12 * (eigen.eigenvalues().maxCoeff() + noise)))
      throw std::invalid_argument(fmt::format("the GPLVM's kernel matrix ({}) is singular", source.name));
    const Eigen::MatrixXd& u = eigen.eigenvectors();
    const Eigen::VectorXd& l = eigen.eigenvalues();  // ascending
    part.weights = u * (l.array() + noise).inverse().matrix().asDiagonal() * (u.transpose() * part.outputs);
    Eigen::Index kept = 0;
    while (kept < count && l(count - 1 - kept) > kVarianceEigenvalue * noise) ++kept;
    part.basis = u.rightCols(kept);
    part.shrink = (l.tail(kept).array() / (l.tail(kept).array() + noise)).matrix();
    part.latent_offset = latent_size_;
    latent_size_ += static_cast<int>(part.latent.cols());
    parts_.push_back(std::move(part));
  }
}

Eigen::VectorXd BoundPoseModel::start_latent(const Eigen::VectorXd& features) const {
  Eigen::VectorXd out(latent_size_);
  // Per part, the latent point of the active pose nearest in the scaled features (the GP's own cost would take
  // M^2 work per candidate).
  for (const Part& part : parts_) {
    const Eigen::VectorXd scaled = part.scales.cwiseProduct(select(features, part.rows) - part.mean);
    Eigen::Index nearest = 0;
    (part.outputs.rowwise() - scaled.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
    out.segment(part.latent_offset, part.latent.cols()) = part.latent.row(nearest).transpose();
  }
  return out;
}

double BoundPoseModel::negative_log_likelihood(const Eigen::VectorXd& y, const Eigen::VectorXd& latent,
                                               Eigen::VectorXd* gradient, Eigen::MatrixXd* hessian) const {
  const Eigen::Index d = dimensions_;
  if (!gplvm_) {
    const Eigen::VectorXd r = y - mean_;
    const Eigen::VectorXd pr = precision_ * r;
    if (gradient != nullptr) *gradient = pr;
    if (hessian != nullptr) *hessian = precision_;
    return 0.5 * r.dot(pr);
  }
  if (gradient != nullptr) gradient->setZero(d + latent_size_);
  if (hessian != nullptr) hessian->setZero(d + latent_size_, d + latent_size_);
  double value = 0.0;
  for (const Part& part : parts_) {
    const GplvmKernel& kernel = part.kernel;
    const Eigen::Index count = part.latent.rows(), q = part.latent.cols();
    const auto dp = static_cast<Eigen::Index>(part.rows.size());
    const Eigen::VectorXd x = latent.segment(part.latent_offset, q);
    Eigen::VectorXd k(count);
    for (Eigen::Index i = 0; i < count; ++i)
      k(i) = kernel.rbf_variance *
             std::exp(-0.5 * kernel.inverse_width * (x - part.latent.row(i).transpose()).squaredNorm());
    const Eigen::VectorXd kb = k.array() + kernel.bias;
    const double noise = kernel.noise_variance;
    const Eigen::VectorXd projected = part.basis.transpose() * kb;  // U^T k(x)
    const double explained = (kb.squaredNorm() - projected.dot(part.shrink.cwiseProduct(projected))) / noise;
    const Eigen::VectorXd predicted = part.weights.transpose() * kb;
    const double variance = std::max(kernel.rbf_variance + kernel.bias + noise - explained, noise);
    const Eigen::VectorXd residual = part.scales.cwiseProduct(select(y, part.rows) - part.mean) - predicted;
    const double r2 = residual.squaredNorm();
    value += 0.5 * r2 / variance + 0.5 * static_cast<double>(dp) * std::log(variance) + 0.5 * x.squaredNorm();
    if (gradient == nullptr && hessian == nullptr) continue;

    // dk/dx: row i is -g k_i (x - x_i)^T (the bias does not depend on x).
    Eigen::MatrixXd dk(count, q);
    for (Eigen::Index i = 0; i < count; ++i)
      dk.row(i) = -kernel.inverse_width * k(i) * (x - part.latent.row(i).transpose()).transpose();
    const Eigen::VectorXd alpha = (kb - part.basis * part.shrink.cwiseProduct(projected)) / noise;  // K^-1 k(x)
    const Eigen::MatrixXd dpredicted = part.weights.transpose() * dk;                               // D_part x q
    const Eigen::VectorXd dvariance = -2.0 * dk.transpose() * alpha;                                // q
    const Eigen::Index column = d + part.latent_offset;
    if (gradient != nullptr) {
      for (Eigen::Index i = 0; i < dp; ++i)
        (*gradient)(part.rows[static_cast<std::size_t>(i)]) = part.scales(i) * residual(i) / variance;
      gradient->segment(column, q) =
          -dpredicted.transpose() * residual / variance +
          (0.5 * static_cast<double>(dp) / variance - 0.5 * r2 / (variance * variance)) * dvariance + x;
    }
    if (hessian != nullptr) {
      // Gauss-Newton on r = (y' - f(x)) / sqrt(v) (v held) and on x itself.
      for (Eigen::Index i = 0; i < dp; ++i) {
        const Eigen::Index row = part.rows[static_cast<std::size_t>(i)];
        (*hessian)(row, row) = part.scales(i) * part.scales(i) / variance;
        hessian->block(row, column, 1, q) = dpredicted.row(i) * (-part.scales(i) / variance);
        hessian->block(column, row, q, 1) = hessian->block(row, column, 1, q).transpose();
      }
      hessian->block(column, column, q, q) = dpredicted.transpose() * dpredicted / variance;
      hessian->block(column, column, q, q).diagonal().array() += 1.0;
    }
  }
  return value;
}

}  // namespace marionette
