// Landmarks fitted onto the built-in character: synthetic landmarks of its own walk (the truth known), from world
// landmarks and from 2D points alone; missing frames; the root's motion; bad input.
#include <cmath>
#include <array>
#include <cstdio>
#include <span>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "capture_fixture.hpp"
#include "marionette/bvh/bvh.hpp"
#include "support/sanitizer.hpp"
#include "marionette/pose_prior/learn_pose_prior.hpp"
#include "marionette/pose_prior/style_prior.hpp"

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

// The first `frames` frames of the built-in walk (67 in all), at 30 fps: short, shorter still under
// AddressSanitizer, so that the suite stays fast there.
constexpr std::size_t kWalkFrames = testing::kAddressSanitizer ? 24 : 40;
// World landmarks, then 2D only (the slower fit: world landmarks alone under AddressSanitizer).
constexpr std::array<bool, 2> kAllInputs = {true, false};
constexpr std::span<const bool> kInputs(kAllInputs.data(), testing::kAddressSanitizer ? 1 : 2);
std::vector<Pose> builtin_walk(std::size_t frames = kWalkFrames) {
  const Character& c = target().character;
  std::vector<Pose> poses = clip_poses(c.skeleton, c.clips.front(), 30.0);
  poses.resize(std::min(poses.size(), frames));
  return poses;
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
  // The root follows the person across the image, not only hip-centred.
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

// The mean distance (mm) of limb joint `joint` (kLimbRoles' order) from the truth over frames [from, end), in
// the camera's frame.
double joint_error(const LandmarkFitResult& fit, std::span<const Pose> truth, const SyntheticView& view, int joint,
                   std::size_t from) {
  const Transform camera = camera_from_model(target().rig, view);
  const Transform fit_camera = fit.model_from_camera.inverse();
  double sum = 0.0;
  int count = 0;
  for (std::size_t f = from; f < truth.size(); ++f, ++count)
    sum += (fit_camera * limb_joint_positions(target().rig, *fit.poses[f])[static_cast<std::size_t>(joint)] -
            camera * limb_joint_positions(target().rig, truth[f])[static_cast<std::size_t>(joint)])
               .norm();
  return 1000.0 / testing::kBuiltinUnitsPerMetre * sum / count;
}

// A hand the image stops showing still follows its world landmarks, not the last frame that showed it.
TEST(LandmarkFit, HiddenJointsFollowTheirWorldLandmarks) {
  const std::vector<Pose> walk = builtin_walk();
  const SyntheticView view = orbit_view(target().rig, hips_centre(walk), 20.0, 350.0);
  LandmarkSequence landmarks = synthetic_landmarks(target().rig, walk, 30.0, view, {}, testing::kBuiltinUnitsPerMetre);
  using L = BodyLandmark;
  for (std::size_t f = 4; f < landmarks.frames.size(); ++f)
    for (L l : {L::left_elbow, L::left_wrist})
      landmarks.frames[f]->image[static_cast<std::size_t>(l)].visibility = 0.1f;
  LandmarkFitOptions options;
  options.filter = false;
  LandmarkFitResult fit;
  ASSERT_TRUE((LandmarkFitJob{&target().rig, &landmarks, options, &fit}.run()));
  const double hand = joint_error(fit, walk, view, 4, 4);  // kLimbRoles: the left hand
  std::printf("figure: the left hand hidden from frame 4 on, exact world landmarks: %.1f mm from the truth\n", hand);
  EXPECT_LT(hand, 15.0);
}

// Seen joints move half way across the image onto their pixels' rays (image_weight): with exact image landmarks
// and world landmarks off by a few centimetres, the fit comes closer to the truth than on the world landmarks
// alone.
TEST(LandmarkFit, SeenJointsMoveTowardsTheirImageRays) {
  const std::vector<Pose> walk = builtin_walk();
  const SyntheticView view = orbit_view(target().rig, hips_centre(walk), 45.0, 350.0);
  const SyntheticNoise noise{.world_offset_metres = 0.04, .world_jitter_metres = 0.0, .seed = 7};
  LandmarkFitOptions world_only;
  world_only.image_weight = 0.0;
  const FitErrors without = fit_synthetic(target().rig, walk, view, noise, true, world_only);
  const FitErrors with = fit_synthetic(target().rig, walk, view, noise, true, {});
  print("builtin walk, world landmarks off by 4 cm, exact image landmarks: world alone", without);
  print("the same, half way onto the image rays", with);
  EXPECT_LT(with.mpjpe, 0.9 * without.mpjpe);
  const LandmarkSequence landmarks =
      synthetic_landmarks(target().rig, walk, 30.0, view, noise, testing::kBuiltinUnitsPerMetre);
  LandmarkFitOptions bad;
  bad.image_weight = 1.5;
  LandmarkFitResult fit;
  EXPECT_FALSE((LandmarkFitJob{&target().rig, &landmarks, bad, &fit}.run()));
}

// The fitted joints' frame-to-frame change (RMS over the limb joints, rig units), from frame `from` on.
double joint_jitter(const LandmarkFitResult& fit, std::size_t from) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t f = from + 1; f < fit.poses.size(); ++f) {
    const std::vector<Eigen::Vector3d> a = limb_joint_positions(target().rig, *fit.poses[f - 1]);
    const std::vector<Eigen::Vector3d> b = limb_joint_positions(target().rig, *fit.poses[f]);
    for (std::size_t j = 0; j < a.size(); ++j, ++count) sum += (b[j] - a[j]).squaredNorm();
  }
  return std::sqrt(sum / count);
}

// Issue 14's goal for still poses, on the fitted joints: the filter lowers their jitter at least 3x, and after a
// step (the person moving 20 cm sideways from one frame to the next) the fitted hips pass half the step within
// one frame.
TEST(LandmarkFit, FilterLowersJointJitterAndLagsAStepAtMostOneFrame) {
  const std::vector<Pose> walk = builtin_walk();
  const std::vector<Pose> still(45, walk[10]);
  const SyntheticView view = orbit_view(target().rig, hips_centre(still), 30.0, 350.0);
  const SyntheticNoise noise{.world_offset_metres = 0.0,
                             .world_jitter_metres = 0.01,
                             .image_offset_pixels = 0.0,
                             .image_jitter_pixels = 1.5,
                             .seed = 9};
  for (bool world : kInputs) {
    LandmarkFitOptions options;
    options.lock_feet = false;  // the filter's effect alone
    LandmarkFitResult filtered, raw;
    testing::fit_synthetic(target().rig, still, view, noise, world, options, &filtered);
    options.filter = false;
    testing::fit_synthetic(target().rig, still, view, noise, world, options, &raw);
    const double ratio = joint_jitter(raw, 15) / joint_jitter(filtered, 15);
    std::printf("figure: still pose, %s: joints' jitter %.2f cm a frame unfiltered, %.2fx lower filtered\n",
                world ? "world landmarks" : "2D only", joint_jitter(raw, 15), ratio);
    EXPECT_GE(ratio, 3.0) << world;
  }
  std::vector<Pose> step = still;
  const Eigen::Vector3d sideways = 20.0 * target().rig.body.col(0);
  for (std::size_t f = 30; f < step.size(); ++f) step[f].translations[0] += sideways;
  for (bool world : kInputs) {
    LandmarkFitResult fit;
    testing::fit_synthetic(target().rig, step, view, {}, world, {}, &fit);
    const auto hips = [&](std::size_t f) {
      const Eigen::Vector3d p = limb_joint_positions(target().rig, *fit.poses[f])[6];
      return fit.model_from_camera.inverse() * p;
    };
    const Transform camera = camera_from_model(target().rig, view);
    const Eigen::Vector3d direction = (camera.linear() * sideways).normalized();
    const double before = hips(29).dot(direction), after = hips(44).dot(direction);
    int lag = 15;
    for (std::size_t f = 30; f < step.size() && lag == 15; ++f)
      if (hips(f).dot(direction) - before >= (after - before) / 2.0) lag = static_cast<int>(f) - 30;
    std::printf("figure: a 20 cm step, %s: the fitted hips pass half of it %d frames after it\n",
                world ? "world landmarks" : "2D only", lag);
    EXPECT_LE(lag, 1) << world;
    EXPECT_NEAR(after - before, 20.0, 4.0) << world;
  }
}

TEST(LandmarkFit, CocoKeypointsAndAPosePrior) {
  const std::vector<Pose> walk = builtin_walk();
  const SyntheticView view = orbit_view(target().rig, hips_centre(walk), 90.0, 350.0);
  LandmarkSequence landmarks = synthetic_landmarks(target().rig, walk, 30.0, view, {}, 100.0, false);
  // COCO-17 has the face's nose, eyes and ears, shoulders to wrists and hips to ankles; no heels, toes, fingers.
  using L = BodyLandmark;
  for (auto& frame : landmarks.frames)
    for (L l : {L::left_eye_inner, L::left_eye_outer, L::right_eye_inner, L::right_eye_outer, L::mouth_left,
                L::mouth_right, L::left_pinky, L::right_pinky, L::left_index, L::right_index, L::left_thumb,
                L::right_thumb, L::left_heel, L::right_heel, L::left_foot_index, L::right_foot_index})
      frame->image[static_cast<std::size_t>(l)].visibility = 0.0f;
  LandmarkFitResult plain;
  ASSERT_TRUE((LandmarkFitJob{&target().rig, &landmarks, {}, &plain}.run()));
  const FitErrors without = testing::fit_errors(target().rig, walk, plain, view, testing::kBuiltinUnitsPerMetre);
  // The built-in walk's own PCA prior (it has seen these poses: this shows the prior is used, not how well it
  // generalises; the evaluation on retargeted mocap does that without one).
  const Character& c = target().character;
  const TrainingClip clip{"walk", &c.skeleton, &c.clips.front()};
  PosePriorOptions prior_options;
  prior_options.kind = PoseModelKind::Pca;
  const PosePrior pca = learn_pose_prior_from_clips(std::span(&clip, 1), prior_options);
  const WeightedPosePrior weighted{&pca, 1.0};
  const auto prior = make_style_prior(c.skeleton, &c.clips.front(), std::span(&weighted, 1));
  LandmarkFitOptions options;
  options.prior = prior.get();
  LandmarkFitResult with_prior;
  ASSERT_TRUE((LandmarkFitJob{&target().rig, &landmarks, options, &with_prior}.run()));
  const FitErrors with = testing::fit_errors(target().rig, walk, with_prior, view, testing::kBuiltinUnitsPerMetre);
  print("builtin walk from the side, COCO-17 keypoints", without);
  print("the same with the walk's PCA prior", with);
  EXPECT_EQ(without.fitted, static_cast<int>(walk.size()));
  EXPECT_LT(without.pa_mpjpe, 150.0);
  EXPECT_LT(with.pa_mpjpe, 0.8 * without.pa_mpjpe);
}

TEST(LandmarkFit, FramesWithNoPersonStayMissing) {
  const std::vector<Pose> walk = builtin_walk();
  const SyntheticView view = orbit_view(target().rig, hips_centre(walk), 0.0, 350.0);
  for (bool world : kInputs) {
    LandmarkSequence landmarks = synthetic_landmarks(target().rig, walk, 30.0, view, {}, 100.0, world);
    for (std::size_t f : {0u, 10u, 11u, 12u}) landmarks.frames[f].reset();
    // A frame whose landmarks are all unseen gives no targets: missing too, not invented.
    for (ImageLandmark& l : landmarks.frames[20]->image) l.visibility = 0.0f;
    if (world) landmarks.frames[20]->world.reset();
    LandmarkFitResult fit;
    ASSERT_TRUE((LandmarkFitJob{&target().rig, &landmarks, {}, &fit}.run()));
    ASSERT_EQ(fit.poses.size(), walk.size());
    for (std::size_t f = 0; f < walk.size(); ++f) {
      const bool missing = f == 0 || f == 10 || f == 11 || f == 12 || f == 20;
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
    // As `marionette retarget` writes its keys as BVH (write_motion_file): every frame to the last one fitted.
    const Skeleton& s = target().character.skeleton;
    const ChannelClip bvh =
        keys_to_channel_clip(s, fit.keys, bvh_export_layout(s, target().character.layout(), fit.keys), 30.0);
    EXPECT_EQ(bvh.frame_count, static_cast<int>(walk.size()));
  }
}

// A person with longer upper arms and shorter shins than the rig: the rig sized to the clip's median lengths
// has them, and fits the person better than the rig as it is.
TEST(LandmarkFit, RigSizedToTheClipsMedianLengths) {
  const Character& c = target().character;
  const LandmarkFitRig& rig = target().rig;
  const std::vector<Pose> walk = builtin_walk();
  // The person: the built-in skeleton with upper arms 1.15 and lower legs 0.9 times as long.
  const std::array<std::pair<int, double>, 4> scaled = {
      {{rig.forearms[0], 1.15}, {rig.forearms[1], 1.15}, {rig.feet[0], 0.9}, {rig.feet[1], 0.9}}};
  Skeleton person;
  for (Joint j : c.skeleton.joints()) {
    for (auto [joint, factor] : scaled)
      if (person.joint_count() == joint) j.offset *= factor;
    person.add_joint(std::move(j));
  }
  for (const EndSite& e : c.skeleton.end_sites()) person.add_end_site(e);
  Pose person_reference = target().reference.pose;
  std::vector<Pose> person_walk = walk;
  for (auto [joint, factor] : scaled) {
    person_reference.translations[static_cast<std::size_t>(joint)] *= factor;
    for (Pose& p : person_walk) p.translations[static_cast<std::size_t>(joint)] *= factor;
  }
  const LandmarkFitRig person_rig = build_landmark_fit_rig(person, c.layout(), rig.map, person_reference);
  const SyntheticView view = orbit_view(rig, hips_centre(walk), 20.0, 350.0);
  const SyntheticNoise noise{.world_offset_metres = 0.0,
                             .world_jitter_metres = 0.01,
                             .image_offset_pixels = 0.0,
                             .image_jitter_pixels = 1.0,
                             .seed = 3};
  const LandmarkSequence landmarks = synthetic_landmarks(person_rig, person_walk, 30.0, view, noise, 100.0);

  const SizedRig sized = size_rig_to_landmarks(rig, landmarks, 100.0);
  const LandmarkFitRig sized_rig = build_landmark_fit_rig(sized.skeleton, c.layout(), rig.map, sized.reference);
  const auto length = [](const LandmarkFitRig& r, int from, int to) {
    return (r.reference_positions[static_cast<std::size_t>(to)] - r.reference_positions[static_cast<std::size_t>(from)])
        .norm();
  };
  for (int side = 0; side < 2; ++side) {
    EXPECT_NEAR(length(sized_rig, sized_rig.upper_arms[side], sized_rig.forearms[side]),
                length(person_rig, person_rig.upper_arms[side], person_rig.forearms[side]), 0.6);
    EXPECT_NEAR(length(sized_rig, sized_rig.lower_legs[side], sized_rig.feet[side]),
                length(person_rig, person_rig.lower_legs[side], person_rig.feet[side]), 0.6);
    EXPECT_NEAR(length(sized_rig, sized_rig.forearms[side], sized_rig.hands[side]),
                length(person_rig, person_rig.forearms[side], person_rig.hands[side]), 0.6);
  }
  // Fitted onto the sized rig and onto the rig as it is, against the person's joints (same joints, same order).
  const auto error = [&](const LandmarkFitRig& onto) {
    LandmarkFitResult fit;
    LandmarkFitJob{&onto, &landmarks, {}, &fit}.run();
    return testing::fit_errors(person_rig, person_walk, fit, view, testing::kBuiltinUnitsPerMetre, &onto);
  };
  const FitErrors as_is = error(rig), resized = error(sized_rig);
  print("a person with longer arms, shorter shins: onto the built-in character", as_is);
  print("the same onto the built-in character sized to the clip", resized);
  EXPECT_LT(resized.mpjpe, as_is.mpjpe);
  EXPECT_THROW((void)size_rig_to_landmarks(rig, synthetic_landmarks(rig, walk, 30.0, view, {}, 100.0, false), 100.0),
               std::invalid_argument);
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
