#include "marionette/pose_prior/pose_prior.hpp"

#include <algorithm>
#include <random>
#include <variant>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "marionette/pose_prior/learn_pose_prior.hpp"
#include "pose_prior/prior_fixture.hpp"

namespace marionette {
namespace {

using testing::BuiltinPrior;

Eigen::VectorXd numeric_gradient(const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
                                 double h = 1e-6) {
  Eigen::VectorXd g(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::VectorXd plus = x, minus = x;
    plus(i) += h;
    minus(i) -= h;
    g(i) = (f(plus) - f(minus)) / (2 * h);
  }
  return g;
}

TEST(GplvmTraining, GradientMatchesCentralDifferences) {
  std::mt19937 random(11);
  std::normal_distribution<double> n(0.0, 1.0);
  const int m = 9, d = 5, q = 2;
  Eigen::MatrixXd outputs(m, d);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < d; ++j) outputs(i, j) = n(random);
  Eigen::VectorXd v(m * q + 4);
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = 0.5 * n(random);
  v.tail(4) << 0.1, -0.3, -2.0, -1.5;
  Eigen::VectorXd analytic;
  gplvm_training_objective(outputs, q, v, &analytic);
  const Eigen::VectorXd numeric =
      numeric_gradient([&](const Eigen::VectorXd& x) { return gplvm_training_objective(outputs, q, x, nullptr); }, v);
  EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), 1e-5 * (1 + numeric.cwiseAbs().maxCoeff()));
}

// -log p over [features, latent] against central differences, and the Hessian positive semi-definite.
void expect_consistent(const PosePrior& prior, const Eigen::MatrixXd& features) {
  std::vector<int> present(static_cast<std::size_t>(features.cols()));
  for (std::size_t i = 0; i < present.size(); ++i) present[i] = static_cast<int>(i);
  const BoundPoseModel model(prior, present);
  const Eigen::Index d = features.cols(), q = model.latent_dimensions();
  std::mt19937 random(2);
  std::normal_distribution<double> n(0.0, 0.05);
  Eigen::VectorXd y = features.row(5).transpose();
  for (Eigen::Index i = 0; i < d; ++i) y(i) += n(random);
  Eigen::VectorXd x = model.start_latent(y);
  ASSERT_EQ(x.size(), q);
  for (Eigen::Index i = 0; i < q; ++i) x(i) += n(random);
  Eigen::VectorXd yx(d + q);
  yx << y, x;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
  model.negative_log_likelihood(y, x, &gradient, &hessian);
  // h = 1e-4: the GP's predicted variance, a difference of two numbers near one, is good to about 1e-10, so
  // smaller steps measure rounding rather than the slope.
  const Eigen::VectorXd numeric = numeric_gradient(
      [&](const Eigen::VectorXd& v) { return model.negative_log_likelihood(v.head(d), v.tail(q), nullptr, nullptr); },
      yx, 1e-4);
  for (Eigen::Index i = 0; i < d + q; ++i)
    EXPECT_NEAR(gradient(i), numeric(i), 1e-4 * (1 + std::abs(numeric(i)))) << prior.kind() << " variable " << i;
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(hessian).eigenvalues().minCoeff(), -1e-9);
}

TEST(PosePrior, GaussianGradientMatchesCentralDifferences) {
  const BuiltinPrior b;
  expect_consistent(b.learn(PoseModelKind::Pca), b.walk_features());
}

TEST(PosePrior, GplvmGradientMatchesCentralDifferences) {
  const BuiltinPrior b;
  for (GplvmParts parts : {GplvmParts::Limbs, GplvmParts::Whole})
    expect_consistent(b.learn(PoseModelKind::Gplvm, 30, parts), b.walk_features());
}

// -log p against the Gaussian process written out with an exact K^-1 (the model keeps only the kernel's
// leading eigenvectors for the variance): sum over parts of |y' - f(x)|^2 / 2v + D/2 log v + |x|^2 / 2.
TEST(PosePrior, GplvmLikelihoodIsTheGaussianProcesses) {
  const BuiltinPrior b;
  const PosePrior prior = b.learn(PoseModelKind::Gplvm);
  const BoundPoseModel model(prior, b.binding.present);
  const Eigen::MatrixXd features = b.walk_features();
  std::mt19937 random(5);
  std::normal_distribution<double> n(0.0, 0.1);
  for (int trial = 0; trial < 8; ++trial) {
    Eigen::VectorXd y = features.row(3 * trial).transpose();
    for (Eigen::Index i = 0; i < y.size(); ++i) y(i) += n(random);
    Eigen::VectorXd x = model.start_latent(y);
    for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += n(random);
    double expected = 0.0;
    Eigen::Index offset = 0;
    for (const GplvmPart& part : std::get<GplvmPoseModel>(prior.model).parts) {
      const Eigen::Index m = part.latent.rows(), q = part.latent.cols();
      const Eigen::VectorXd xp = x.segment(offset, q);
      offset += q;
      Eigen::MatrixXd k(m, m);
      Eigen::VectorXd kx(m);
      for (Eigen::Index i = 0; i < m; ++i) {
        kx(i) = part.kernel(xp, part.latent.row(i).transpose());
        for (Eigen::Index j = 0; j < m; ++j)
          k(i, j) = part.kernel(part.latent.row(i).transpose(), part.latent.row(j).transpose()) +
                    (i == j ? part.kernel.noise_variance : 0.0);
      }
      const Eigen::LLT<Eigen::MatrixXd> llt(k);
      const Eigen::VectorXd alpha = llt.solve(kx);
      const double v = part.kernel(xp, xp) + part.kernel.noise_variance - kx.dot(alpha);
      Eigen::VectorXd scaled(static_cast<Eigen::Index>(part.features.size()));
      for (std::size_t i = 0; i < part.features.size(); ++i) {
        const auto c = static_cast<Eigen::Index>(i);
        scaled(c) = part.scales(c) * (y(part.features[i]) - part.mean(c));
      }
      const Eigen::VectorXd residual = scaled - part.outputs.transpose() * alpha;
      expected += 0.5 * residual.squaredNorm() / v + 0.5 * static_cast<double>(scaled.size()) * std::log(v) +
                  0.5 * xp.squaredNorm();
    }
    EXPECT_NEAR(model.negative_log_likelihood(y, x, nullptr, nullptr), expected, 1e-6 * (1 + std::abs(expected)));
  }
}

TEST(PosePrior, GplvmLimbsPartitionTheFeatures) {
  const BuiltinPrior b;
  const PosePrior prior = b.learn(PoseModelKind::Gplvm, 5);
  const auto& parts = std::get<GplvmPoseModel>(prior.model).parts;
  ASSERT_EQ(parts.size(), 4u);
  std::vector<int> count(static_cast<std::size_t>(b.layout.dimensions()), 0);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    EXPECT_EQ(parts[p].name, body_part_name(static_cast<BodyPart>(p)));
    EXPECT_EQ(parts[p].latent.cols(), 2);
    EXPECT_TRUE(std::is_sorted(parts[p].features.begin(), parts[p].features.end()));
    for (int f : parts[p].features) ++count[static_cast<std::size_t>(f)];
  }
  EXPECT_EQ(std::count(count.begin(), count.end(), 1), b.layout.dimensions());
  // The hips' tilt and height go with the legs.
  EXPECT_EQ(parts[0].features.back(), b.layout.dimensions() - 1);
  EXPECT_EQ(prior.latent_dimensions(), 8);
  EXPECT_EQ(BoundPoseModel(prior, b.binding.present).latent_dimensions(), 8);
}

// An arm moved far from the walk leaves the gradient of -log p over the legs' features and latent point as it
// was: the legs keep their prior. One GPLVM for the whole body shares its latent point, and the arm pulls on it.
TEST(PosePrior, GplvmPartsAreIndependent) {
  const BuiltinPrior b;
  const auto arm = static_cast<std::size_t>(*b.character.skeleton.find("LeftForeArm"));
  Pose bent = b.walk[4];
  bent.rotations[arm] = Eigen::Quaterniond(Eigen::AngleAxisd(1.8, Eigen::Vector3d::UnitX())) * bent.rotations[arm];
  for (GplvmParts parts : {GplvmParts::Limbs, GplvmParts::Whole}) {
    const PosePrior prior = b.learn(PoseModelKind::Gplvm, 30, parts);
    const BoundPoseModel model(prior, b.binding.present);
    Eigen::VectorXd f, g, gradient, moved;
    pose_features(b.binding, b.walk[4], f);
    pose_features(b.binding, bent, g);
    const Eigen::VectorXd latent = model.start_latent(f);
    model.negative_log_likelihood(f, latent, &gradient, nullptr);
    model.negative_log_likelihood(g, latent, &moved, nullptr);
    // The first part's latent point (the legs', or the whole body's), and with Limbs the legs' features.
    double change = (moved.segment(f.size(), 2) - gradient.segment(f.size(), 2)).cwiseAbs().maxCoeff();
    if (parts == GplvmParts::Limbs) {
      for (int c : std::get<GplvmPoseModel>(prior.model).parts[0].features) change += std::abs(moved(c) - gradient(c));
      EXPECT_LT(change, 1e-12);
    } else {
      EXPECT_GT(change, 1e-3);
    }
  }
}

TEST(PosePrior, LearningLowersTheGplvmObjective) {
  const BuiltinPrior b;
  const Eigen::MatrixXd features = b.walk_features();
  PosePriorOptions options;
  options.latent = 2;
  options.active = 40;
  options.iterations = 40;
  // Each part's objective, step by step (steps 1 to 40 are the first part's, 41 to 80 the second's, ...).
  std::vector<std::vector<double>> objective(kBodyPartCount);
  learn_pose_prior(b.layout, features, options, [&](int step, int steps, double value) {
    EXPECT_EQ(steps, kBodyPartCount * options.iterations);
    objective[static_cast<std::size_t>((step - 1) / options.iterations)].push_back(value);
  });
  for (const std::vector<double>& part : objective) {
    ASSERT_GE(part.size(), 10u);
    EXPECT_LT(part.back(), part.front() - 1.0);
  }
}

TEST(PosePrior, TrainingPosesAreMoreLikelyThanJitteredOnes) {
  const BuiltinPrior b;
  std::mt19937 random(4);
  for (PoseModelKind kind : {PoseModelKind::Pca, PoseModelKind::Gplvm}) {
    const PosePrior prior = b.learn(kind);
    const BoundPoseModel model(prior, b.binding.present);
    double training = 0, jittered = 0;
    Eigen::VectorXd f;
    for (std::size_t i = 0; i < b.walk.size(); i += 5) {
      pose_features(b.binding, b.walk[i], f);
      training += model.negative_log_likelihood(f, model.start_latent(f), nullptr, nullptr);
      pose_features(b.binding, testing::jitter(b.walk[i], 0.4, random), f);
      jittered += model.negative_log_likelihood(f, model.start_latent(f), nullptr, nullptr);
    }
    EXPECT_LT(training, jittered) << prior.kind();
  }
}

TEST(PosePrior, RefusesBadOptions) {
  const BuiltinPrior b;
  PosePriorOptions options;
  options.latent = 0;
  EXPECT_THROW(learn_pose_prior(b.layout, b.walk_features(), options), std::invalid_argument);
  options.latent = 2;
  EXPECT_THROW(learn_pose_prior(b.layout, b.walk_features().topRows(1), options), std::invalid_argument);
  EXPECT_THROW(learn_pose_prior(b.layout, b.walk_features().leftCols(3), options), std::invalid_argument);
  for (double noise : {0.0, 1e-5, 1.5}) {
    options.minimum_noise = noise;
    EXPECT_THROW(learn_pose_prior(b.layout, b.walk_features(), options), std::invalid_argument) << noise;
  }
}

TEST(PosePrior, GplvmNoiseStaysAtOrAboveItsFloor) {
  // The built-in walk is one smooth cycle: learned freely, the GP explains almost all of it.
  const BuiltinPrior b;
  PosePriorOptions options;
  options.latent = 2;
  options.active = 40;
  options.iterations = 60;
  for (double floor : {1e-3, 0.3}) {
    options.minimum_noise = floor;
    const PosePrior prior = learn_pose_prior(b.layout, b.walk_features(), options);
    for (const GplvmPart& part : std::get<GplvmPoseModel>(prior.model).parts) {
      const double noise = part.kernel.noise_variance;
      EXPECT_GE(noise, floor * (1.0 - 1e-9)) << part.name;
      if (floor > 0.1) {
        EXPECT_NEAR(noise, floor, 1e-6 * floor) << part.name;
      }
    }
  }
}

}  // namespace
}  // namespace marionette
