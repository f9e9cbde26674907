#include "marionette/pose_prior/style_prior.hpp"

#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "marionette/ik/ik_solve_job.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "pose_prior/prior_fixture.hpp"

namespace marionette {
namespace {

using testing::BuiltinPrior;

// The prior at `pose` moved by variables v = [w_0 .. w_{n-1}, t, latent] (from zero).
double moved(const StylePrior& prior, const Pose& pose, const Eigen::VectorXd& latent, const Eigen::VectorXd& v) {
  Pose p = pose;
  const int n = pose.joint_count();
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d w = v.segment<3>(3 * j);
    if (w.norm() > 0)
      p.rotations[static_cast<std::size_t>(j)] =
          Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized())) * pose.rotations[static_cast<std::size_t>(j)];
  }
  p.translations[0] += v.segment<3>(3 * n);
  return prior.evaluate(p, latent + v.tail(latent.size()), nullptr, nullptr);
}

TEST(StylePrior, GradientMatchesCentralDifferences) {
  const BuiltinPrior b;
  for (PoseModelKind kind : {PoseModelKind::Pca, PoseModelKind::Gplvm}) {
    const PosePrior learned = b.learn(kind, 30);
    const WeightedPosePrior parts[] = {{&learned, 0.7}, {&learned, 0.3}};
    const StylePrior prior(b.character.skeleton, b.reference, &b.map, parts);
    std::mt19937 random(9);
    const Pose pose = testing::jitter(b.walk[9], 0.2, random);
    Eigen::VectorXd latent;
    prior.start_latent(pose, latent);
    ASSERT_EQ(latent.size(), prior.latent_dimensions());
    Eigen::VectorXd gradient;
    Eigen::MatrixXd hessian;
    const double value = prior.evaluate(pose, latent, &gradient, &hessian);
    EXPECT_NEAR(value, moved(prior, pose, latent, Eigen::VectorXd::Zero(gradient.size())), 1e-12);
    const double h = 1e-4;  // see pose_prior_test.cpp: the GP's variance limits the precision
    for (Eigen::Index i = 0; i < gradient.size(); ++i) {
      Eigen::VectorXd plus = Eigen::VectorXd::Zero(gradient.size()), minus = plus;
      plus(i) = h;
      minus(i) = -h;
      const double numeric = (moved(prior, pose, latent, plus) - moved(prior, pose, latent, minus)) / (2 * h);
      EXPECT_NEAR(gradient(i), numeric, 1e-4 * (1 + std::abs(numeric))) << learned.kind() << " variable " << i;
    }
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(hessian).eigenvalues().minCoeff(), -1e-8);
  }
}

struct Solve {
  Pose pose;
  IkResult result;
};

Solve solve(const BuiltinPrior& b, const Pose& start, const Pose& goal, const IkPosePrior* prior) {
  const Skeleton& s = b.character.skeleton;
  std::vector<Transform> model(static_cast<std::size_t>(s.joint_count()));
  LocalToModelJob{&s, &goal, Transform::Identity(), model}.run();
  std::vector<IkEffector> effectors;
  for (HumanoidRole role : {HumanoidRole::LeftHand, HumanoidRole::RightHand, HumanoidRole::LeftFoot,
                            HumanoidRole::RightFoot, HumanoidRole::Head}) {
    const int j = b.map.joint(role);
    effectors.push_back({j, model[static_cast<std::size_t>(j)].translation(), 1.0});
  }
  Solve out{start, {}};
  IkSolveJob job;
  job.skeleton = &s;
  job.layout = b.character.layout();
  job.start = &start;
  job.effectors = effectors;
  job.prior = prior;
  job.options.solve_root_translation = true;
  job.output = &out.pose;
  out.result = job.run();
  return out;
}

TEST(StyleIk, MeetsReachableTargetsWithinTheTolerance) {
  const BuiltinPrior b;
  std::mt19937 random(1);
  for (PoseModelKind kind : {PoseModelKind::Pca, PoseModelKind::Gplvm}) {
    const PosePrior learned = b.learn(kind);
    const WeightedPosePrior parts[] = {{&learned, 1.0}};
    const StylePrior prior(b.character.skeleton, b.reference, &b.map, parts);
    for (std::size_t frame = 0; frame < b.walk.size(); frame += 11) {
      // Targets from a walk pose, the start another one: every target is reachable.
      const Solve s =
          solve(b, b.walk[(frame + 17) % b.walk.size()], testing::jitter(b.walk[frame], 0.1, random), &prior);
      ASSERT_TRUE(s.result.valid);
      EXPECT_TRUE(s.result.converged) << learned.kind() << " frame " << frame;
      for (double r : s.result.residuals) EXPECT_LE(r, 1e-4);
      EXPECT_GT(s.result.prior_iterations, 0);
    }
  }
}

TEST(StyleIk, ThePriorMakesTheSolvedPoseMoreLikely) {
  const BuiltinPrior b;
  const PosePrior learned = b.learn(PoseModelKind::Gplvm);
  const WeightedPosePrior parts[] = {{&learned, 1.0}};
  const StylePrior prior(b.character.skeleton, b.reference, &b.map, parts);
  std::mt19937 random(6);
  double with = 0, without = 0;
  for (std::size_t frame = 0; frame < b.walk.size(); frame += 9) {
    const Pose start = b.walk[(frame + 23) % b.walk.size()];
    const Pose goal = b.walk[frame];
    const Solve a = solve(b, start, goal, &prior);
    const Solve c = solve(b, start, goal, nullptr);
    Eigen::VectorXd latent;
    prior.start_latent(c.pose, latent);
    with += a.result.prior_energy;
    without += prior.evaluate(c.pose, latent, nullptr, nullptr);
  }
  EXPECT_LT(with, without);
}

}  // namespace
}  // namespace marionette
