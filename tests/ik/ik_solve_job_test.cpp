// IkSolveJob: analytic Jacobian against central differences, reachable targets (built-in character and shared
// BVH skeletons), pins, joints outside the chains, unreachable targets, singular poses and limits.
#include <cmath>
#include <random>
#include <set>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/animation/clip.hpp"
#include "marionette/character/character.hpp"
#include "marionette/ik/ik_solve_job.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skeleton/normalization.hpp"
#include "allocation_counter.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

std::vector<Transform> model_of(const Skeleton& s, const Pose& pose) {
  std::vector<Transform> model(static_cast<std::size_t>(s.joint_count()));
  LocalToModelJob{&s, &pose, Transform::Identity(), model}.run();
  return model;
}

Eigen::Vector3d position(const Skeleton& s, const Pose& pose, int joint) {
  return model_of(s, pose)[static_cast<std::size_t>(joint)].translation();
}

double rest_height(const Skeleton& s) {
  const Eigen::AlignedBox3d box = skeleton_bounds(s, model_of(s, rest_pose(s)));
  return box.sizes().maxCoeff();
}

Pose frame_pose(const Character& c, double time) {
  Pose pose = rest_pose(c.skeleton);
  if (!c.clips.empty()) ClipPlayer(c.skeleton, c.clips[0]).sample(time, WrapMode::Clamp, pose);
  return pose;
}

// A solve of `effectors` on `s` from `start` into `out` (every ancestor, unless chain_length says otherwise);
// tests set pins, limits and options on it as they need.
IkSolveJob solve_job(const Skeleton& s, const ChannelLayout* layout, const Pose& start,
                     std::span<const IkEffector> effectors, Pose& out, int chain_length = 0) {
  IkSolveJob job;
  job.skeleton = &s;
  job.layout = layout;
  job.start = &start;
  job.effectors = effectors;
  job.chain_length = chain_length;
  job.output = &out;
  return job;
}

int joint(const Skeleton& s, const std::string& name) {
  const std::optional<int> j = s.find(name);
  if (!j) throw std::runtime_error("no joint " + name);
  return *j;
}

// Turns each of the first `chain` rotatable ancestors of `effector` by random angles up to `degrees`: a pose
// whose effector position the solver can reach for sure.
void perturb_chain(const Skeleton& s, const ChannelLayout* layout, int effector, int chain, double degrees,
                   std::mt19937& rng, Pose& pose) {
  std::uniform_real_distribution<double> angle(-degrees, degrees);
  int j = s.joint(effector).parent;
  for (int count = 0; j >= 0 && (chain <= 0 || count < chain); ++count, j = s.joint(j).parent) {
    if (!ik_can_rotate(layout, j)) continue;
    const EulerOrder order = editing_order(layout, j);
    const Eigen::Vector3d e = quaternion_to_euler(pose.rotations[static_cast<std::size_t>(j)], order) +
                              Eigen::Vector3d(angle(rng), angle(rng), angle(rng)) * kDegreesToRadians;
    pose.rotations[static_cast<std::size_t>(j)] = euler_to_quaternion(e, order);
  }
}

void expect_jacobian_matches_central_differences(const IkSolveJob& job) {
  const Skeleton& s = *job.skeleton;
  Eigen::MatrixXd analytic;
  std::vector<IkDof> dofs;
  ASSERT_TRUE(job.jacobian(analytic, &dofs));
  ASSERT_EQ(static_cast<std::size_t>(analytic.cols()), dofs.size());
  ASSERT_GT(analytic.cols(), 0);
  std::vector<int> effectors;
  for (const IkEffector& e : job.effectors) effectors.push_back(e.joint);
  for (int pin : job.pins) effectors.push_back(pin);
  ASSERT_EQ(analytic.rows(), static_cast<Eigen::Index>(3 * effectors.size()));
  const double h = 1e-6;
  double worst = 0.0;
  for (std::size_t c = 0; c < dofs.size(); ++c) {
    const IkDof& dof = dofs[c];
    Pose plus = *job.start, minus = *job.start;
    const auto j = static_cast<std::size_t>(dof.joint);
    if (dof.channel < 3) {
      const EulerOrder order = editing_order(job.layout, dof.joint);
      const Eigen::Vector3d e = quaternion_to_euler(job.start->rotations[j], order);
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d(dof.channel) = h;
      plus.rotations[j] = euler_to_quaternion(e + d, order);
      minus.rotations[j] = euler_to_quaternion(e - d, order);
    } else {
      plus.translations[j](dof.channel - 3) += h;
      minus.translations[j](dof.channel - 3) -= h;
    }
    const std::vector<Transform> mp = model_of(s, plus), mm = model_of(s, minus);
    for (std::size_t e = 0; e < effectors.size(); ++e) {
      const double weight = e < job.effectors.size() ? job.effectors[e].weight : job.options.pin_weight;
      const Eigen::Vector3d numeric = weight *
                                      (mp[static_cast<std::size_t>(effectors[e])].translation() -
                                       mm[static_cast<std::size_t>(effectors[e])].translation()) /
                                      (2.0 * h);
      const Eigen::Vector3d got = analytic.block<3, 1>(static_cast<Eigen::Index>(3 * e), static_cast<Eigen::Index>(c));
      worst = std::max(worst, (numeric - got).cwiseAbs().maxCoeff());
    }
  }
  // Relative to the largest entry (file units per radian), so the bound means the same in cm and in inches.
  EXPECT_LE(worst, 1e-4 * std::max(1.0, analytic.cwiseAbs().maxCoeff()));
}

TEST(IkJacobian, MatchesCentralDifferencesOnTheBuiltinWalk) {
  const Character c = load_character("builtin:");
  const Skeleton& s = c.skeleton;
  const Pose start = frame_pose(c, 0.4);
  Pose out;
  const std::vector<IkEffector> effectors = {{joint(s, "LeftHand"), Eigen::Vector3d(10, 120, 20), 1.0},
                                             {joint(s, "RightFoot"), Eigen::Vector3d(-9, 5, 10), 0.5}};
  const std::vector<int> pins = {joint(s, "Head")};
  IkSolveJob job = solve_job(s, c.layout(), start, effectors, out);
  job.pins = pins;
  job.options.solve_root_translation = true;
  expect_jacobian_matches_central_differences(job);
  job.chain_length = 2;
  expect_jacobian_matches_central_differences(job);
}

TEST(IkJacobian, MatchesCentralDifferencesWithRestRotationsAndScale) {
  // A glTF-like chain: no channels (every joint rotates in XYZ), rest rotations and non-uniform scale.
  Skeleton s;
  Joint root;
  root.name = "root";
  s.add_joint(root);
  for (int i = 1; i < 6; ++i) {
    Joint j;
    j.name = "j" + std::to_string(i);
    j.parent = i - 1;
    j.offset = Eigen::Vector3d(0.3, 1.0, -0.2 * i);
    j.rest_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    j.rest_scale = Eigen::Vector3d(1.0 + 0.1 * i, 0.8, 1.2);
    s.add_joint(j);
  }
  const Pose start = rest_pose(s);
  ASSERT_FALSE(start.scales.empty());
  Pose out;
  const std::vector<IkEffector> effectors = {{5, Eigen::Vector3d(1, 2, 3), 1.0}, {3, Eigen::Vector3d(0, 1, 0), 2.0}};
  IkSolveJob job = solve_job(s, nullptr, start, effectors, out);
  job.options.solve_root_translation = true;
  expect_jacobian_matches_central_differences(job);

  // And the solve converges through the scaled frames.
  Pose goal = start;
  std::mt19937 rng(3);
  perturb_chain(s, nullptr, 5, 0, 25.0, rng, goal);
  const std::vector<IkEffector> reachable = {{5, position(s, goal, 5), 1.0}};
  job.effectors = reachable;
  job.options.tolerance = 1e-7;
  const IkResult r = job.run();
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.converged) << r.residuals[0];
  EXPECT_LE((position(s, out, 5) - reachable[0].target).norm(), 1e-6);
}

struct ReachCase {
  std::string spec;
  std::vector<std::string> effectors;
  int chain = 0;
};

// Targets from a randomly turned copy of a clip frame: every effector reachable at once.
void expect_reachable_targets_converge(const ReachCase& rc, std::uint32_t seed) {
  SCOPED_TRACE(rc.spec);
  const Character c = load_character(rc.spec);
  const Skeleton& s = c.skeleton;
  const double height = rest_height(s);
  const Pose start = frame_pose(c, 0.5);
  Pose goal = start;
  std::mt19937 rng(seed);
  std::vector<IkEffector> effectors;
  for (const std::string& name : rc.effectors) effectors.push_back({joint(s, name), Eigen::Vector3d::Zero(), 1.0});
  for (const IkEffector& e : effectors) perturb_chain(s, c.layout(), e.joint, rc.chain, 20.0, rng, goal);
  for (IkEffector& e : effectors) e.target = position(s, goal, e.joint);

  Pose out;
  IkSolveJob job = solve_job(s, c.layout(), start, effectors, out, rc.chain);
  job.options.tolerance = 1e-5 * height;
  job.options.max_iterations = 200;
  const IkResult r = job.run();
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.converged);
  const std::vector<Transform> model = model_of(s, out);
  for (const IkEffector& e : effectors)
    EXPECT_LE((model[static_cast<std::size_t>(e.joint)].translation() - e.target).norm(), 1e-4 * height)
        << s.joint(e.joint).name;
  // Joints outside the chains keep their rotation bit for bit; every joint keeps its translation.
  const std::set<int> moved(r.moved_joints.begin(), r.moved_joints.end());
  for (int j = 0; j < s.joint_count(); ++j) {
    const auto i = static_cast<std::size_t>(j);
    EXPECT_EQ(out.translations[i], start.translations[i]);
    if (!moved.count(j)) {
      EXPECT_EQ(out.rotations[i].coeffs(), start.rotations[i].coeffs()) << s.joint(j).name;
    }
  }
}

TEST(IkSolve, ReachableTargetsConvergeOnTheBuiltinCharacter) {
  expect_reachable_targets_converge({"builtin:", {"LeftHand"}, 3}, 1);
  expect_reachable_targets_converge({"builtin:", {"LeftHand"}, 0}, 2);
  expect_reachable_targets_converge({"builtin:", {"LeftHand", "RightHand", "LeftFoot", "RightFoot"}, 0}, 3);
  expect_reachable_targets_converge({"builtin:", {"Head", "RightFoot"}, 2}, 4);
}

TEST(IkSolve, ReachableTargetsConvergeOnSharedBvhSkeletons) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const std::string dir = testing::shared_data_dir().string();
  expect_reachable_targets_converge({dir + "/bvh/cmu/01_01.bvh", {"LeftHand"}, 4}, 5);
  expect_reachable_targets_converge({dir + "/bvh/cmu/01_01.bvh", {"LeftHand", "RightHand", "LeftFoot", "RightFoot"}, 0},
                                    6);
  expect_reachable_targets_converge({dir + "/bvh/lafan1/Geno_bind.bvh", {"LeftHand", "RightFoot"}, 0}, 7);
  expect_reachable_targets_converge(
      {dir + "/bvh/bandai-locomotion/dataset-2_walk-turn-left_normal_001.bvh", {"Hand_L", "Foot_R"}, 0}, 8);
}

TEST(IkSolve, PinsHoldWhileAnotherJointIsDragged) {
  const Character c = load_character("builtin:");
  const Skeleton& s = c.skeleton;
  const double height = rest_height(s);
  const Pose start = frame_pose(c, 0.3);
  const int hand = joint(s, "LeftHand");
  Pose goal = start;
  std::mt19937 rng(11);
  perturb_chain(s, c.layout(), hand, 3, 25.0, rng, goal);  // arm only: the pins below stay satisfiable
  const std::vector<IkEffector> effectors = {{hand, position(s, goal, hand), 1.0}};
  const std::vector<int> pins = {joint(s, "RightHand"), joint(s, "Head"), joint(s, "LeftFoot")};
  Pose out;
  IkSolveJob job = solve_job(s, c.layout(), start, effectors, out);
  job.pins = pins;
  job.options.tolerance = 1e-5 * height;
  job.options.solve_root_translation = true;
  const IkResult r = job.run();
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.converged);
  ASSERT_EQ(r.residuals.size(), 4u);
  const std::vector<Transform> before = model_of(s, start), after = model_of(s, out);
  EXPECT_LE((after[static_cast<std::size_t>(hand)].translation() - effectors[0].target).norm(), 1e-4 * height);
  for (int pin : pins)
    EXPECT_LE((after[static_cast<std::size_t>(pin)].translation() - before[static_cast<std::size_t>(pin)].translation())
                  .norm(),
              1e-4 * height)
        << s.joint(pin).name;
}

TEST(IkSolve, UnreachableTargetsSettleMonotonicallyAndStayFinite) {
  const Character c = load_character("builtin:");
  const Skeleton& s = c.skeleton;
  const int hand = joint(s, "LeftHand");
  for (const double time : {0.0, 0.7}) {
    const Pose start = frame_pose(c, time);
    for (const Eigen::Vector3d& target :
         {Eigen::Vector3d(400, 130, 0), Eigen::Vector3d(0, 400, 300), Eigen::Vector3d(-200, -300, 50)}) {
      Pose out;
      std::vector<double> history;
      const std::vector<IkEffector> effectors = {{hand, target, 1.0}};
      // Chain 3: LeftForeArm, LeftArm, LeftShoulder; the shoulder joint stays put.
      IkSolveJob job = solve_job(s, c.layout(), start, effectors, out, 3);
      job.error_history = &history;
      job.options.max_iterations = 300;
      const IkResult r = job.run();
      ASSERT_TRUE(r.valid);
      EXPECT_FALSE(r.converged);
      ASSERT_GE(history.size(), 2u);
      for (std::size_t i = 1; i < history.size(); ++i) EXPECT_LE(history[i], history[i - 1]) << i;
      for (const Eigen::Quaterniond& q : out.rotations) EXPECT_TRUE(q.coeffs().allFinite());
      EXPECT_TRUE(std::isfinite(r.residuals[0]));
      // As far as it goes: the arm (shoulder to hand, 15 + 28 + 25 cm) points at the target.
      const std::vector<Transform> model = model_of(s, out);
      const Eigen::Vector3d shoulder = model[static_cast<std::size_t>(joint(s, "LeftShoulder"))].translation();
      const double best = (target - shoulder).norm() - 68.0;
      EXPECT_NEAR(r.residuals[0], best, 1e-3 * best);
      // Solving again from there never goes back: no jitter.
      Pose again;
      job.start = &out;
      job.output = &again;
      job.error_history = nullptr;
      const IkResult r2 = job.run();
      EXPECT_LE(r2.residuals[0], r.residuals[0]);
      EXPECT_GE(r2.residuals[0], best - 1e-9 * best);
    }
  }
}

TEST(IkSolve, StraightArmIsStable) {
  // Rest pose: a T-pose, the left arm straight along +x. Targets on the arm's line are singular for it.
  const Character c = load_character("builtin:");
  const Skeleton& s = c.skeleton;
  const Pose start = rest_pose(s);
  const int hand = joint(s, "LeftHand");
  const Eigen::Vector3d at = position(s, start, hand);
  for (const Eigen::Vector3d& target :
       {Eigen::Vector3d(at + Eigen::Vector3d(50, 0, 0)), Eigen::Vector3d(at - Eigen::Vector3d(20, 0, 0)),
        Eigen::Vector3d(at + Eigen::Vector3d(0, 1e-3, 0))}) {
    Pose out;
    std::vector<double> history;
    const std::vector<IkEffector> effectors = {{hand, target, 1.0}};
    IkSolveJob job = solve_job(s, c.layout(), start, effectors, out, 3);
    job.error_history = &history;
    const IkResult r = job.run();
    ASSERT_TRUE(r.valid);
    for (std::size_t i = 1; i < history.size(); ++i) EXPECT_LE(history[i], history[i - 1]);
    for (const Eigen::Quaterniond& q : out.rotations) EXPECT_TRUE(q.coeffs().allFinite());
    EXPECT_LE(r.residuals[0], (target - at).norm() + 1e-9);
  }
}

TEST(IkSolve, JointLimitsHold) {
  const Character c = load_character("builtin:");
  const Skeleton& s = c.skeleton;
  const Pose start = rest_pose(s);
  const int hand = joint(s, "LeftHand"), elbow = joint(s, "LeftForeArm"), shoulder = joint(s, "LeftArm");
  JointLimits limits(s.joint_count());
  for (int k = 0; k < 3; ++k) {
    limits.joints[static_cast<std::size_t>(elbow)][static_cast<std::size_t>(k)] = {true, -10.0, 10.0};
    limits.joints[static_cast<std::size_t>(shoulder)][static_cast<std::size_t>(k)] = {true, -30.0, 30.0};
  }
  // Far up and back: past what the limited arm can do.
  const std::vector<IkEffector> effectors = {{hand, position(s, start, hand) + Eigen::Vector3d(-40, 50, -20), 1.0}};
  Pose out;
  std::vector<Eigen::Vector3d> degrees(static_cast<std::size_t>(s.joint_count()), Eigen::Vector3d::Zero());
  std::vector<double> history;
  IkSolveJob job = solve_job(s, c.layout(), start, effectors, out, 2);
  job.limits = &limits;
  job.output_degrees = degrees;
  job.error_history = &history;
  const IkResult r = job.run();
  ASSERT_TRUE(r.valid);
  ASSERT_EQ(r.moved_joints, (std::vector<int>{shoulder, elbow}));
  for (int j : r.moved_joints)
    for (int k = 0; k < 3; ++k) {
      const AxisLimit& limit = limits.joints[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)];
      EXPECT_GE(degrees[static_cast<std::size_t>(j)](k), limit.min_degrees - 1e-9);
      EXPECT_LE(degrees[static_cast<std::size_t>(j)](k), limit.max_degrees + 1e-9);
    }
  EXPECT_LT(history.back(), history.front());
  // The degrees describe the rotations written.
  for (int j : r.moved_joints)
    EXPECT_TRUE(
        euler_to_quaternion(degrees[static_cast<std::size_t>(j)] * kDegreesToRadians, editing_order(c.layout(), j))
            .isApprox(out.rotations[static_cast<std::size_t>(j)], 1e-12));
}

TEST(IkSolve, BadInputIsRefusedWithoutWork) {
  const Character c = load_character("builtin:");
  const Skeleton& s = c.skeleton;
  const Pose start = rest_pose(s);
  Pose out;
  IkSolveJob job;
  job.skeleton = &s;
  job.layout = c.layout();
  job.start = &start;
  job.output = &out;
  EXPECT_TRUE(job.validate());  // nothing to reach: a no-op
  std::vector<IkEffector> effectors = {{99, Eigen::Vector3d::Zero(), 1.0}};
  job.effectors = effectors;
  EXPECT_FALSE(job.validate());
  EXPECT_FALSE(job.run().valid);
  effectors[0] = {3, Eigen::Vector3d(std::nan(""), 0, 0), 1.0};
  EXPECT_FALSE(job.validate());
  effectors[0] = {3, Eigen::Vector3d::Zero(), -1.0};
  EXPECT_FALSE(job.validate());
  effectors[0] = {3, Eigen::Vector3d::Zero(), 1.0};
  EXPECT_TRUE(job.validate());
  const std::vector<int> pins = {-1};
  job.pins = pins;
  EXPECT_FALSE(job.validate());
  job.pins = {};
  job.options.damping = 0.0;
  EXPECT_FALSE(job.validate());
  job.options = {};
  JointLimits wrong(3);
  job.limits = &wrong;
  EXPECT_FALSE(job.validate());
  job.limits = nullptr;
  Pose short_pose(2);
  job.start = &short_pose;
  EXPECT_FALSE(job.validate());
}

TEST(IkSolve, AWorkspaceMakesRepeatedSolvesMatch) {
  const Character c = load_character("builtin:");
  const Skeleton& s = c.skeleton;
  const Pose start = frame_pose(c, 0.2);
  const std::vector<IkEffector> effectors = {{joint(s, "RightHand"), Eigen::Vector3d(-40, 150, 30), 1.0}};
  IkWorkspace workspace;
  Pose a, b;
  IkSolveJob job = solve_job(s, c.layout(), start, effectors, a);
  const IkResult ra = job.run();
  job.workspace = &workspace;
  job.output = &b;
  job.run();
  const IkResult rb = job.run();
  EXPECT_EQ(ra.iterations, rb.iterations);
  for (int j = 0; j < s.joint_count(); ++j)
    EXPECT_EQ(a.rotations[static_cast<std::size_t>(j)].coeffs(), b.rotations[static_cast<std::size_t>(j)].coeffs());
}

TEST(IkSolve, IterationsAllocateNothing) {
  if (testing::allocation_count() < 0) GTEST_SKIP() << "allocations are not counted under AddressSanitizer";
  const Character c = load_character("builtin:");
  const Skeleton& s = c.skeleton;
  const Pose start = frame_pose(c, 0.2);
  // Unreachable, so the solve runs to its iteration limit.
  const std::vector<IkEffector> effectors = {{joint(s, "LeftHand"), Eigen::Vector3d(500, 300, 100), 1.0},
                                             {joint(s, "RightFoot"), Eigen::Vector3d(-30, -200, 10), 1.0}};
  const std::vector<int> pins = {joint(s, "Head")};
  IkWorkspace workspace;
  Pose out = start;
  IkSolveJob job = solve_job(s, c.layout(), start, effectors, out);
  job.pins = pins;
  job.workspace = &workspace;
  job.options.solve_root_translation = true;
  job.options.tolerance = 0.0;
  const auto allocations_of_a_solve = [&](int iterations) {
    job.options.max_iterations = iterations;
    job.run();  // sizes the workspace
    const long before = testing::allocation_count();
    const IkResult r = job.run();
    EXPECT_GE(r.iterations, std::min(iterations, 3));
    return testing::allocation_count() - before;
  };
  const long one = allocations_of_a_solve(1);
  EXPECT_EQ(allocations_of_a_solve(40), one);
}

}  // namespace
}  // namespace marionette
