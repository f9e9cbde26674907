// TwoBoneIkJob on the built-in character's legs (walk frames, bent knees; the rest pose, straight ones) and
// on small chains with scale and a moved skeleton root: reachable targets exactly, unreachable ones at the
// clamped reach on the line to them, the bend plane, the pole, the foot's kept rotation, the subtree against a
// fresh LocalToModelJob, validate() and allocations.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/animation/clip.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/ik/two_bone_ik.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "allocation_counter.hpp"

namespace marionette {
namespace {

const Character& character() {
  static const Character c = builtin_character();
  return c;
}
const Skeleton& skeleton() { return character().skeleton; }
int joint(const char* name) { return *skeleton().find(name); }

Pose walk_pose(double time) {
  Pose pose = rest_pose(skeleton());
  ClipPlayer(skeleton(), character().clips.front()).sample(time, WrapMode::Loop, pose);
  return pose;
}

std::vector<Transform> model_of(const Skeleton& s, const Pose& pose, const Transform& root = Transform::Identity()) {
  std::vector<Transform> model(static_cast<std::size_t>(s.joint_count()));
  LocalToModelJob{&s, &pose, root, model}.run();
  return model;
}

// A solve of the left leg (LeftUpLeg, LeftLeg, LeftFoot).
TwoBoneIkJob left_leg(Pose& pose, std::vector<Transform>& model, const Eigen::Vector3d& target) {
  TwoBoneIkJob job;
  job.skeleton = &skeleton();
  job.root = joint("LeftUpLeg");
  job.mid = joint("LeftLeg");
  job.tip = joint("LeftFoot");
  job.target = target;
  job.pose = &pose;
  job.model = model;
  return job;
}

void expect_near(const Transform& a, const Transform& b, double tolerance, const char* what) {
  EXPECT_LE((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), tolerance) << what;
}

// Every joint's model transform is what forward kinematics of the changed pose gives.
void expect_model_matches(const Skeleton& s, const Pose& pose, const std::vector<Transform>& model,
                          const Transform& root = Transform::Identity()) {
  const std::vector<Transform> fresh = model_of(s, pose, root);
  for (std::size_t j = 0; j < fresh.size(); ++j)
    expect_near(model[j], fresh[j], 1e-9, s.joint(static_cast<int>(j)).name.c_str());
}

Eigen::Vector3d position(const std::vector<Transform>& model, int j) {
  return model[static_cast<std::size_t>(j)].translation();
}

TEST(TwoBoneIk, ReachesReachableTargetsExactlyAndKeepsTheFootsRotation) {
  for (const double time : {0.0, 0.3, 0.7, 1.6}) {
    for (const Eigen::Vector3d& offset : {Eigen::Vector3d(5, 10, 3), Eigen::Vector3d(-8, 4, -12),
                                          Eigen::Vector3d(0, 25, 20), Eigen::Vector3d(3, -1, 2)}) {
      Pose pose = walk_pose(time);
      std::vector<Transform> model = model_of(skeleton(), pose);
      const Transform foot_before = model[static_cast<std::size_t>(joint("LeftFoot"))];
      // The foot moved by `offset`, pulled within 0.95 of the leg's reach.
      const Eigen::Vector3d hip = position(model, joint("LeftUpLeg")), knee = position(model, joint("LeftLeg"));
      const double reach = (knee - hip).norm() + (foot_before.translation() - knee).norm();
      Eigen::Vector3d target = foot_before.translation() + offset - hip;
      target = hip + target.normalized() * std::min(target.norm(), 0.95 * reach);
      ASSERT_TRUE(left_leg(pose, model, target).run());
      EXPECT_LE((position(model, joint("LeftFoot")) - target).norm(), 1e-9) << time;
      EXPECT_LE(
          (model[static_cast<std::size_t>(joint("LeftFoot"))].linear() - foot_before.linear()).cwiseAbs().maxCoeff(),
          1e-9);
      expect_model_matches(skeleton(), pose, model);
    }
  }
}

TEST(TwoBoneIk, ChangesOnlyTheChainsRotationsAndTheRootsSubtree) {
  Pose pose = walk_pose(0.4);
  const Pose before = pose;
  std::vector<Transform> model = model_of(skeleton(), pose);
  const std::vector<Transform> model_before = model;
  ASSERT_TRUE(left_leg(pose, model, position(model, joint("LeftFoot")) + Eigen::Vector3d(2, 8, 6)).run());
  for (int j = 0; j < skeleton().joint_count(); ++j) {
    const auto i = static_cast<std::size_t>(j);
    EXPECT_EQ(pose.translations[i], before.translations[i]);
    const bool chain = j == joint("LeftUpLeg") || j == joint("LeftLeg") || j == joint("LeftFoot");
    if (!chain) {
      EXPECT_EQ(pose.rotations[i].coeffs(), before.rotations[i].coeffs()) << j;
    }
    const bool subtree = chain || j == joint("LeftToeBase");
    if (!subtree) {
      EXPECT_EQ(model[i].matrix(), model_before[i].matrix()) << j;
    }
  }
  EXPECT_NE(position(model, joint("LeftToeBase")), position(model_before, joint("LeftToeBase")));
}

TEST(TwoBoneIk, AnUnreachableTargetEndsOnTheLineToItAtTheClampedReach) {
  Pose pose = walk_pose(0.3);
  std::vector<Transform> model = model_of(skeleton(), pose);
  const Eigen::Vector3d hip = position(model, joint("LeftUpLeg"));
  const double upper = (position(model, joint("LeftLeg")) - hip).norm();
  const double lower = (position(model, joint("LeftFoot")) - position(model, joint("LeftLeg"))).norm();
  const Eigen::Vector3d direction = Eigen::Vector3d(0.3, -1, 0.4).normalized();

  TwoBoneIkJob job = left_leg(pose, model, hip + 500 * direction);
  ASSERT_TRUE(job.run());
  const Eigen::Vector3d reached = position(model, joint("LeftFoot")) - hip;
  EXPECT_NEAR(reached.norm(), job.max_extension * (upper + lower), 1e-9);
  EXPECT_LE((reached.normalized() - direction).norm(), 1e-9);
  expect_model_matches(skeleton(), pose, model);

  // Too near: folded to |upper - lower|, still towards the target.
  job.target = hip + 0.5 * direction;
  ASSERT_TRUE(job.run());
  const Eigen::Vector3d folded = position(model, joint("LeftFoot")) - hip;
  EXPECT_NEAR(folded.norm(), std::abs(upper - lower), 1e-9);
  EXPECT_LE((folded.normalized() - direction).norm(), 1e-9);

  // max_extension 1: the straight leg.
  job.max_extension = 1.0;
  job.target = hip + 500 * direction;
  ASSERT_TRUE(job.run());
  EXPECT_NEAR((position(model, joint("LeftFoot")) - hip).norm(), upper + lower, 1e-9);
}

TEST(TwoBoneIk, WithoutAPoleTheKneeStaysInItsBendPlane) {
  Pose pose = walk_pose(0.3);
  std::vector<Transform> model = model_of(skeleton(), pose);
  const Eigen::Vector3d a = position(model, joint("LeftUpLeg")), b = position(model, joint("LeftLeg")),
                        c = position(model, joint("LeftFoot"));
  const Eigen::Vector3d normal = (b - a).cross(c - b).normalized();
  ASSERT_GT((b - a).cross(c - b).norm(), 1.0) << "the walk bends the knee";
  // The knee's side of the line from the hip to the foot, in the plane.
  const Eigen::Vector3d side = normal.cross(c - a).normalized();
  const double side_before = (b - a).dot(side);
  for (const double along : {0.7, 0.85, 0.95}) {
    // A target in the plane: the line to the foot shortened or lengthened and turned within the plane.
    const Eigen::Vector3d target = a + Eigen::AngleAxisd(0.3, normal) * (along * (c - a));
    ASSERT_TRUE(left_leg(pose, model, target).run());
    const Eigen::Vector3d knee = position(model, joint("LeftLeg"));
    EXPECT_NEAR((knee - a).dot(normal), 0, 1e-9) << along;
    EXPECT_NEAR((position(model, joint("LeftFoot")) - a).dot(normal), 0, 1e-9);
    EXPECT_LE((position(model, joint("LeftFoot")) - target).norm(), 1e-9);
    // Same side of the line as before.
    const Eigen::Vector3d line = (target - a).normalized();
    EXPECT_GT((knee - a).dot(normal.cross(line)) * side_before, 0) << along;
  }
}

TEST(TwoBoneIk, APolePutsTheKneeInThePlaneOfTheTargetAndThePole) {
  Pose pose = walk_pose(0.9);
  std::vector<Transform> model = model_of(skeleton(), pose);
  const Eigen::Vector3d a = position(model, joint("LeftUpLeg"));
  for (const Eigen::Vector3d& pole_offset :
       {Eigen::Vector3d(0, -40, 60), Eigen::Vector3d(50, -40, 0), Eigen::Vector3d(0, -40, -60)}) {
    const Eigen::Vector3d target = a + Eigen::Vector3d(4, -70, 15);
    TwoBoneIkJob job = left_leg(pose, model, target);
    job.pole = a + pole_offset;
    ASSERT_TRUE(job.run());
    const Eigen::Vector3d knee = position(model, joint("LeftLeg")) - a;
    const Eigen::Vector3d line = (target - a).normalized();
    const Eigen::Vector3d normal = line.cross(pole_offset).normalized();
    EXPECT_NEAR(knee.dot(normal), 0, 1e-9);
    EXPECT_GT((knee - knee.dot(line) * line).dot(pole_offset), 0) << "the knee is on the pole's side";
    EXPECT_LE((position(model, joint("LeftFoot")) - target).norm(), 1e-9);
    expect_model_matches(skeleton(), pose, model);
  }
}

TEST(TwoBoneIk, AStraightLegBendsAboutTheKneesXAxis) {
  Pose pose = rest_pose(skeleton());  // legs straight down, every joint's frame the model's
  std::vector<Transform> model = model_of(skeleton(), pose);
  const Eigen::Vector3d a = position(model, joint("LeftUpLeg"));
  const Eigen::Vector3d target = a + Eigen::Vector3d(0, -70, 0);
  ASSERT_TRUE(left_leg(pose, model, target).run());
  EXPECT_LE((position(model, joint("LeftFoot")) - target).norm(), 1e-9);
  const Eigen::Vector3d knee = position(model, joint("LeftLeg")) - a;
  EXPECT_NEAR(knee.x(), 0, 1e-9);
  EXPECT_GT(std::abs(knee.z()), 10);
  expect_model_matches(skeleton(), pose, model);
}

// A chain with its upper bone at the skeleton's root, under a moved and turned root transform, with scales.
Skeleton three_joint_chain() {
  Skeleton s;
  Joint hip;
  hip.name = "hip";
  s.add_joint(hip);
  Joint knee;
  knee.name = "knee";
  knee.parent = 0;
  knee.offset = {0, -4, 0.5};
  s.add_joint(knee);
  Joint ankle;
  ankle.name = "ankle";
  ankle.parent = 1;
  ankle.offset = {0, -3, -0.5};
  s.add_joint(ankle);
  Joint toe;
  toe.name = "toe";
  toe.parent = 2;
  toe.offset = {0, -0.5, 1};
  s.add_joint(toe);
  return s;
}

TEST(TwoBoneIk, ARootJointUnderAMovedFrameAndScaledJoints) {
  const Skeleton s = three_joint_chain();
  const Transform root =
      Transform(Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 0.5).normalized()) *
                Eigen::Scaling(2.0));
  for (const bool scaled : {false, true}) {
    Pose pose = rest_pose(s);
    pose.rotations[1] = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX());
    pose.rotations[2] = Eigen::AngleAxisd(-0.3, Eigen::Vector3d(1, 1, 0).normalized());
    // Uniform scale above the knee and the ankle, any scale on the tip's own joint and below.
    if (scaled) pose.scales = {Eigen::Vector3d::Constant(1.5), Eigen::Vector3d::Constant(0.8), {1, 2, 3}, {0.5, 1, 1}};
    std::vector<Transform> model = model_of(s, pose, root);
    const Transform ankle_before = model[2];
    const Eigen::Vector3d target = model[2].translation() + Eigen::Vector3d(1, 2, -1);
    TwoBoneIkJob job;
    job.skeleton = &s;
    job.root = 0;
    job.mid = 1;
    job.tip = 2;
    job.target = target;
    job.pose = &pose;
    job.model = model;
    ASSERT_TRUE(job.run());
    EXPECT_LE((model[2].translation() - target).norm(), 1e-9) << scaled;
    expect_near(Transform(Eigen::Translation3d(model[2].translation()) * ankle_before.linear()), model[2], 1e-9,
                "the ankle's model rotation and scale are kept");
    expect_model_matches(s, pose, model, root);
  }
}

TEST(TwoBoneIk, RunAllocatesNothing) {
  if (testing::allocation_count() < 0) GTEST_SKIP() << "allocations are not counted under AddressSanitizer";
  Pose pose = walk_pose(0.3);
  std::vector<Transform> model = model_of(skeleton(), pose);
  TwoBoneIkJob job = left_leg(pose, model, position(model, joint("LeftFoot")) + Eigen::Vector3d(1, 5, 2));
  job.pole = position(model, joint("LeftUpLeg")) + Eigen::Vector3d(0, 0, 50);
  const long before = testing::allocation_count();
  ASSERT_TRUE(job.run());
  EXPECT_EQ(testing::allocation_count(), before);
}

TEST(TwoBoneIk, ValidateRefusesWhatDoesNotFitAndRunThenChangesNothing) {
  Pose pose = walk_pose(0.3);
  std::vector<Transform> model = model_of(skeleton(), pose);
  const Eigen::Vector3d target = position(model, joint("LeftFoot")) + Eigen::Vector3d(1, 5, 2);
  EXPECT_TRUE(left_leg(pose, model, target).validate());

  std::vector<TwoBoneIkJob> wrong;
  const auto with = [&](auto change) {
    TwoBoneIkJob job = left_leg(pose, model, target);
    change(job);
    wrong.push_back(job);
  };
  with([](TwoBoneIkJob& j) { j.skeleton = nullptr; });
  with([](TwoBoneIkJob& j) { j.pose = nullptr; });
  with([](TwoBoneIkJob& j) { j.root = -1; });
  with([](TwoBoneIkJob& j) { j.tip = 22; });
  with([](TwoBoneIkJob& j) { j.root = joint("Hips"); });     // not mid's parent
  with([](TwoBoneIkJob& j) { j.mid = joint("RightLeg"); });  // not tip's parent
  with([](TwoBoneIkJob& j) { j.model = j.model.first(5); });
  with([](TwoBoneIkJob& j) { j.target.x() = std::nan(""); });
  with([](TwoBoneIkJob& j) { j.pole = Eigen::Vector3d(0, INFINITY, 0); });
  with([](TwoBoneIkJob& j) { j.max_extension = 0; });
  with([](TwoBoneIkJob& j) { j.max_extension = 1.01; });
  Pose short_pose(3), scaled_wrong = pose;
  scaled_wrong.scales.resize(2, Eigen::Vector3d::Ones());
  with([&](TwoBoneIkJob& j) { j.pose = &short_pose; });
  with([&](TwoBoneIkJob& j) { j.pose = &scaled_wrong; });
  // A bone of no length: the knee where the hip is.
  std::vector<Transform> collapsed = model;
  collapsed[static_cast<std::size_t>(joint("LeftLeg"))].translation() = position(model, joint("LeftUpLeg"));
  with([&](TwoBoneIkJob& j) { j.model = collapsed; });

  const Pose pose_before = pose;
  const std::vector<Transform> model_before = model;
  for (std::size_t i = 0; i < wrong.size(); ++i) {
    EXPECT_FALSE(wrong[i].validate()) << i;
    EXPECT_FALSE(wrong[i].run()) << i;
  }
  for (std::size_t j = 0; j < model.size(); ++j) {
    EXPECT_EQ(model[j].matrix(), model_before[j].matrix());
    EXPECT_EQ(pose.rotations[j].coeffs(), pose_before.rotations[j].coeffs());
  }
}

}  // namespace
}  // namespace marionette
