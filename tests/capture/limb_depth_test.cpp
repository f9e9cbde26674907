// Depth ambiguities resolved over frames: a leg whose knee the estimator's depth bends forwards (anatomy turns
// it), a frame whose estimator depth points the wrong way (continuity carries the right sign through it), and
// frames read facing the wrong way (mirrored back).
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "capture_fixture.hpp"
#include "marionette/capture/limb_depth.hpp"
#include "marionette/pose_prior/learn_pose_prior.hpp"

namespace marionette {
namespace {

constexpr double kLeg = 87.0;  // the body's scale: a leg length in the units below (cm)

// A person 4 m in front of the camera facing it (camera axes: x right, y down, z forward): the left leg's hip
// at the origin's height, its thigh raised `thigh_degrees` towards the camera, the shin hanging straight down
// (a knee flexed by as much); the estimator's depths of the knee and ankle relative to the hip are
// `estimated_knee_depth` (cm, + away from the camera).
LimbDepthFrame raised_knee(double thigh_degrees, double estimated_knee_depth, double time) {
  const double a = thigh_degrees * std::numbers::pi / 180.0;
  const Eigen::Vector3d hip(10.0, 0.0, 400.0);
  const Eigen::Vector3d knee = hip + 45.0 * Eigen::Vector3d(0.0, std::cos(a), -std::sin(a));
  const Eigen::Vector3d ankle = knee + Eigen::Vector3d(0.0, 42.0, 0.0);
  LimbView leg;
  leg.leg = true;
  leg.root = hip;
  leg.rays = {hip.normalized(), knee.normalized(), ankle.normalized()};
  leg.lengths = {45.0, 42.0};
  leg.estimate = {hip, Eigen::Vector3d(knee.x(), knee.y(), hip.z() + estimated_knee_depth),
                  Eigen::Vector3d(ankle.x(), ankle.y(), hip.z() + estimated_knee_depth)};
  leg.torso.col(0) = Eigen::Vector3d::UnitX();   // the person's left: the image's right
  leg.torso.col(1) = -Eigen::Vector3d::UnitY();  // up
  leg.torso.col(2) = -Eigen::Vector3d::UnitZ();  // forward: towards the camera
  LimbDepthFrame frame;
  frame.time = time;
  frame.limbs.fill(leg);  // the four limbs are solved independently: every one is this leg
  return frame;
}

TEST(LimbDepth, ReadingsAreTheTwoDepthsTheBonesLengthsLeave) {
  const LimbDepthFrame frame = raised_knee(40.0, 0.0, 0.0);
  const std::array<LimbReading, kLimbReadingCount> readings = limb_readings(frame.limbs[0]);
  const LimbView& leg = frame.limbs[0];
  for (const LimbReading& r : readings) {
    EXPECT_NEAR((r[0] - leg.root).norm(), 45.0, 1e-9);
    EXPECT_NEAR((r[1] - r[0]).norm(), 42.0, 1e-9);
  }
  // The knee towards the camera (reading 0) and away (1), mirror images about the hip's depth.
  EXPECT_LT(readings[0][0].z(), leg.root.z() - 20.0);
  EXPECT_NEAR(readings[1][0].z() - leg.root.z(), leg.root.z() - readings[0][0].z(), 1e-9);
}

TEST(LimbDepth, AnatomyTurnsAKneeTheEstimatorBendsForwards) {
  // The estimator puts the knee 5 cm behind the hip; it is 29 cm in front of it.
  const std::vector<std::optional<LimbDepthFrame>> frames = {raised_knee(40.0, 5.0, 0.0)};
  LimbDepthOptions options;
  options.anatomy = false;
  const std::optional<LimbDepthChoice> without = resolve_limb_depths(frames, kLeg, options).front();
  options.anatomy = true;
  const std::optional<LimbDepthChoice> with = resolve_limb_depths(frames, kLeg, options).front();
  ASSERT_TRUE(without && with);
  EXPECT_EQ(without->signs[0][0], 1);  // the estimator's way: the knee bent forwards
  EXPECT_EQ(with->signs[0][0], -1);    // the knee towards the camera, flexed backwards
  EXPECT_LT(with->joints[0][0].z(), frames[0]->limbs[0].root.z() - 20.0);
}

TEST(LimbDepth, ContinuityCarriesTheSignThroughAFrameTheEstimatorGetsWrong) {
  // Five frames of the same raised knee; the estimator sees it 20 cm in front of the hip, except in the middle
  // frame: 8 cm behind.
  std::vector<std::optional<LimbDepthFrame>> frames;
  for (int f = 0; f < 5; ++f) frames.push_back(raised_knee(35.0, f == 2 ? 8.0 : -20.0, f / 30.0));
  LimbDepthOptions options;
  options.anatomy = false;  // the estimator and continuity alone
  options.continuity = false;
  const std::vector<std::optional<LimbDepthChoice>> without = resolve_limb_depths(frames, kLeg, options);
  options.continuity = true;
  const std::vector<std::optional<LimbDepthChoice>> with = resolve_limb_depths(frames, kLeg, options);
  for (int f = 0; f < 5; ++f) {
    ASSERT_TRUE(without[f] && with[f]);
    EXPECT_EQ(without[f]->signs[0][0], f == 2 ? 1 : -1) << f;
    EXPECT_EQ(with[f]->signs[0][0], -1) << f;
  }
  // A gap starts a new run: the frame after it stands alone.
  frames[1].reset();
  frames.resize(3);
  const std::vector<std::optional<LimbDepthChoice>> cut = resolve_limb_depths(frames, kLeg, options);
  EXPECT_FALSE(cut[1]);
  ASSERT_TRUE(cut[2]);
  EXPECT_EQ(cut[2]->signs[0][0], 1);
}

TEST(BodyFacing, FramesReadFacingAwayAreMirroredBack) {
  const testing::BuiltinTarget target;
  std::vector<Pose> walk = clip_poses(target.character.skeleton, target.character.clips.front(), 30.0);
  walk.resize(20);
  const Eigen::Vector3d centre = limb_joint_positions(target.rig, walk[10])[6];
  const SyntheticView view = testing::orbit_view(target.rig, centre, 20.0, 350.0);
  LandmarkSequence landmarks =
      synthetic_landmarks(target.rig, walk, 30.0, view, {}, testing::kBuiltinUnitsPerMetre, true);
  EXPECT_EQ(mirrored_frames(landmarks, {}), std::vector<char>(20, 0));
  // Mirroring twice gives the frame back.
  const LandmarkFrame twice = mirrored_landmarks(mirrored_landmarks(*landmarks.frames[3]));
  for (int i = 0; i < kBodyLandmarkCount; ++i) {
    EXPECT_EQ(twice.image[i].x, landmarks.frames[3]->image[i].x);
    EXPECT_EQ((*twice.world)[i], (*landmarks.frames[3]->world)[i]);
  }
  for (std::size_t f = 8; f < 11; ++f) landmarks.frames[f] = mirrored_landmarks(*landmarks.frames[f]);
  std::vector<char> expected(20, 0);
  for (std::size_t f = 8; f < 11; ++f) expected[f] = 1;
  EXPECT_EQ(mirrored_frames(landmarks, {}), expected);
}

}  // namespace
}  // namespace marionette
