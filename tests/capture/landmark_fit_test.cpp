// Landmarks fitted onto the built-in character: synthetic landmarks of its own walk (the truth known), from world
// landmarks and from 2D points alone; missing frames; the root's motion; bad input.
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "capture_fixture.hpp"
#include "marionette/pose_prior/learn_pose_prior.hpp"

namespace marionette {
namespace {

using testing::BuiltinTarget;
using testing::fit_synthetic;
using testing::FitErrors;
using testing::orbit_view;

const BuiltinTarget& target() {
  static const BuiltinTarget t;
  return t;
}

std::vector<Pose> builtin_walk() {
  const Character& c = target().character;
  return clip_poses(c.skeleton, c.clips.front(), 30.0);
}

// The walk moving forward at 1.2 m/s, so that the root travels in front of the camera.
std::vector<Pose> walking_forward() {
  std::vector<Pose> poses = builtin_walk();
  const Eigen::Vector3d forward = target().rig.body.col(2);
  for (std::size_t f = 0; f < poses.size(); ++f)
    poses[f].translations[0] += 120.0 / 30.0 * static_cast<double>(f) * forward;
  return poses;
}

Eigen::Vector3d hips_centre(const std::vector<Pose>& poses) {
  const Pose& middle = poses[poses.size() / 2];
  return limb_joint_positions(target().rig, middle)[6] / 2.0 + limb_joint_positions(target().rig, middle)[7] / 2.0;
}

void print(const char* what, const FitErrors& e) {
  std::printf("figure: %s: MPJPE %.1f mm, PA-MPJPE %.1f mm, hips %.1f mm, %d frames\n", what, e.mpjpe, e.pa_mpjpe,
              e.root, e.fitted);
}

TEST(LandmarkFit, ExactLandmarksGiveTheWalkBack) {
  const std::vector<Pose> walk = builtin_walk();
  const SyntheticView view = orbit_view(target().rig, hips_centre(walk), 20.0, 350.0);
  LandmarkFitOptions options;
  options.filter = false;
  const FitErrors world = fit_synthetic(target().rig, walk, view, {}, true, options);
  const FitErrors image = fit_synthetic(target().rig, walk, view, {}, false, options);
  print("builtin walk, exact world landmarks", world);
  print("builtin walk, exact 2D landmarks", image);
  EXPECT_EQ(world.fitted, static_cast<int>(walk.size()));
  EXPECT_LT(world.mpjpe, 10.0);
  EXPECT_LT(world.root, 20.0);
  EXPECT_EQ(image.fitted, static_cast<int>(walk.size()));
  // 2D only, even exact, cannot tell a limb swinging towards the camera from one swinging away: the bound only
  // catches a broken fit (see the evaluation's table).
  EXPECT_LT(image.pa_mpjpe, 150.0);
  EXPECT_LT(image.root, 150.0);
}

TEST(LandmarkFit, NoisyLandmarksOfAWalkMovingForward) {
  const std::vector<Pose> walk = walking_forward();
  const SyntheticView view = orbit_view(target().rig, hips_centre(walk), 45.0, 450.0);
  const SyntheticNoise noise{.world_offset_metres = 0.015,
                             .world_jitter_metres = 0.01,
                             .image_offset_pixels = 2.0,
                             .image_jitter_pixels = 1.5,
                             .seed = 4};
  const FitErrors world = fit_synthetic(target().rig, walk, view, noise, true, {});
  const FitErrors image = fit_synthetic(target().rig, walk, view, noise, false, {});
  print("builtin walk moving forward, noisy world landmarks", world);
  print("builtin walk moving forward, noisy 2D landmarks", image);
  // The noise is about 31 mm per landmark in 3D.
  EXPECT_LT(world.mpjpe, 40.0);
  EXPECT_LT(world.pa_mpjpe, 30.0);
  // The root follows the person across the image, not only hip-centred: the walk covers 2.6 m.
  EXPECT_LT(world.root, 150.0);
  EXPECT_LT(image.pa_mpjpe, 150.0);
}

TEST(LandmarkFit, SeenFromBehind) {
  const std::vector<Pose> walk = builtin_walk();
  const SyntheticView view = orbit_view(target().rig, hips_centre(walk), 180.0, 350.0);
  LandmarkFitOptions options;
  options.filter = false;
  const FitErrors world = fit_synthetic(target().rig, walk, view, {}, true, options);
  const FitErrors image = fit_synthetic(target().rig, walk, view, {}, false, options);
  print("builtin walk from behind, exact world landmarks", world);
  print("builtin walk from behind, exact 2D landmarks", image);
  EXPECT_LT(world.mpjpe, 10.0);
  EXPECT_LT(image.pa_mpjpe, 150.0);
}

TEST(LandmarkFit, FramesWithNoPersonStayMissing) {
  const std::vector<Pose> walk = builtin_walk();
  const SyntheticView view = orbit_view(target().rig, hips_centre(walk), 0.0, 350.0);
  for (bool world : {true, false}) {
    LandmarkSequence landmarks = synthetic_landmarks(target().rig, walk, 30.0, view, {}, 100.0, world);
    for (std::size_t f : {0u, 20u, 21u, 22u}) landmarks.frames[f].reset();
    // A frame whose landmarks are all unseen gives no targets: missing too, not invented.
    for (ImageLandmark& l : landmarks.frames[40]->image) l.visibility = 0.0f;
    if (world) landmarks.frames[40]->world.reset();
    LandmarkFitResult fit;
    ASSERT_TRUE((LandmarkFitJob{&target().rig, &landmarks, {}, &fit}.run()));
    ASSERT_EQ(fit.poses.size(), walk.size());
    for (std::size_t f = 0; f < walk.size(); ++f) {
      const bool missing = f == 0 || f == 20 || f == 21 || f == 22 || f == 40;
      EXPECT_EQ(fit.poses[f].has_value(), !missing) << f;
      EXPECT_EQ(fit.frames[f].found, !missing) << f;
      if (!missing) {
        EXPECT_EQ(fit.frames[f].world, world) << f;
        EXPECT_LT(fit.frames[f].reprojection_error, 10.0) << f;
      }
    }
    // The keys (what write_motion_file takes) are the fitted frames only, at their times.
    ASSERT_EQ(fit.keys.keys.size(), walk.size() - 5);
    EXPECT_DOUBLE_EQ(fit.keys.keys.front().time, 1.0 / 30.0);
    EXPECT_EQ(validate_pose_keys(fit.keys, target().character.skeleton.joint_count()), "");
  }
}

TEST(LandmarkFit, RefusesBadInputAndRigsWithoutLimbs) {
  const std::vector<Pose> walk = builtin_walk();
  const SyntheticView view = orbit_view(target().rig, hips_centre(walk), 0.0, 350.0);
  const LandmarkSequence good = synthetic_landmarks(target().rig, std::span(walk).first(5), 30.0, view, {}, 100.0);
  LandmarkFitResult fit;
  EXPECT_TRUE((LandmarkFitJob{&target().rig, &good, {}, &fit}.validate()));
  LandmarkSequence bad = good;
  bad.frames[3]->time = bad.frames[2]->time;  // times must increase
  EXPECT_FALSE((LandmarkFitJob{&target().rig, &bad, {}, &fit}.run()));
  bad = good;
  bad.frames[1]->image[5].x = std::nanf("");
  EXPECT_FALSE((LandmarkFitJob{&target().rig, &bad, {}, &fit}.validate()));
  bad = good;
  (*bad.frames[1]->world)[3].y() = std::numeric_limits<float>::infinity();
  EXPECT_FALSE((LandmarkFitJob{&target().rig, &bad, {}, &fit}.validate()));
  bad = good;
  bad.width = 0;
  EXPECT_FALSE((LandmarkFitJob{&target().rig, &bad, {}, &fit}.validate()));
  LandmarkFitOptions options;
  options.vertical_fov_degrees = 0.0;
  EXPECT_FALSE((LandmarkFitJob{&target().rig, &good, options, &fit}.validate()));
  EXPECT_FALSE((LandmarkFitJob{&target().rig, &good, {}, nullptr}.validate()));

  HumanoidMap no_forearm = target().reference.detection.map;
  no_forearm.roles[static_cast<int>(HumanoidRole::LeftForearm)].clear();
  const Character& c = target().character;
  try {
    build_landmark_fit_rig(c.skeleton, c.layout(), no_forearm, target().reference.pose);
    ADD_FAILURE() << "a rig without a left forearm was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("left_forearm"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace marionette
