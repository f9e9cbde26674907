// The fitting measured where the truth is known: mocap clips of ../shared/data (a Bandai walk, CMU 01_01)
// retargeted onto the built-in character, MediaPipe's landmarks computed from its joints (synthetic_landmarks.hpp:
// the 12 limb joints, hips, toes at their joints; face, heels and fingers from offsets), noise added (a fixed
// offset per landmark, 1.5 cm in the world and 2 px in the image, and jitter every frame, 1 cm and 1.5 px, on a
// 640x480 image), seen by cameras 4 m away, then fitted back. Prints the table of MPJPE (hip-centred) and
// PA-MPJPE over the 12 limb joints, in mm, and the hips' position error, for world landmarks and for 2D only.
#include <array>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "capture_fixture.hpp"
#include "marionette/retarget/retarget_clip.hpp"
#include "support/sanitizer.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

using testing::BuiltinTarget;
using testing::FitErrors;

const BuiltinTarget& target() {
  static const BuiltinTarget t;
  return t;
}

// `frames` frames at 30 fps from `from_seconds` of the file's clip, retargeted onto the built-in character.
std::vector<Pose> retargeted(const std::string& file, double from_seconds, int frames) {
  const Character source = load_character(testing::shared_data(file).string());
  const HumanoidReference from = find_humanoid_reference(source.skeleton, &source.clips.front(), std::nullopt);
  const BuiltinTarget& t = target();
  const RetargetRig rig =
      build_retarget_rig({&source.skeleton, &from.detection.map, &from.pose, source.layout()},
                         {&t.character.skeleton, &t.reference.detection.map, &t.reference.pose, t.character.layout()});
  // The frames wanted only, feet planted as retarget_clip plants them.
  RetargetPlayer player(rig, source.clips.front(), {.fps = 30.0});
  std::vector<Pose> poses;
  for (int f = static_cast<int>(from_seconds * 30.0);
       f < player.frame_count() && static_cast<int>(poses.size()) < frames; ++f) {
    poses.emplace_back(t.character.skeleton.joint_count());
    player.sample(f / 30.0, poses.back());
  }
  return poses;
}

Eigen::Vector3d mean_hips(const std::vector<Pose>& poses) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Pose& p : poses) {
    const std::vector<Eigen::Vector3d> limbs = limb_joint_positions(target().rig, p);
    sum += (limbs[6] + limbs[7]) / 2.0;
  }
  return sum / static_cast<double>(poses.size());
}

// 1.5 s a clip from two cameras; under AddressSanitizer 1 s from one, so that the suite stays fast there.
constexpr int kFrames = testing::kAddressSanitizer ? 30 : 45;
constexpr std::array<double, 2> kAllYaws = {0.0, 60.0};
constexpr std::span<const double> kYaws(kAllYaws.data(), testing::kAddressSanitizer ? 1 : 2);

TEST(CaptureEvaluation, SyntheticLandmarksOfRetargetedMocap) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  struct Case {
    const char* name;
    const char* file;
    double from_seconds;
  };
  const SyntheticNoise noise{.world_offset_metres = 0.015,
                             .world_jitter_metres = 0.01,
                             .image_offset_pixels = 2.0,
                             .image_jitter_pixels = 1.5,
                             .seed = 11};
  std::printf(
      "figure: | clip | camera | world MPJPE | world PA-MPJPE | world hips | 2D MPJPE | 2D PA-MPJPE | 2D hips |\n");
  double world_sum = 0.0, image_sum = 0.0;
  int count = 0;
  for (const Case& c : {Case{"Bandai walk", "bvh/bandai-locomotion/dataset-2_walk_normal_001.bvh", 1.0},
                        Case{"CMU 01_01", "bvh/cmu/01_01.bvh", 4.0}}) {
    const std::vector<Pose> truth = retargeted(c.file, c.from_seconds, kFrames);
    ASSERT_EQ(truth.size(), static_cast<std::size_t>(kFrames)) << c.name;
    for (double yaw : kYaws) {
      const SyntheticView view = testing::orbit_view(target().rig, mean_hips(truth), yaw, 400.0);
      const FitErrors world = testing::fit_synthetic(target().rig, truth, view, noise, true, {});
      const FitErrors image = testing::fit_synthetic(target().rig, truth, view, noise, false, {});
      std::printf("figure: | %s | %.0f deg | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", c.name, yaw, world.mpjpe,
                  world.pa_mpjpe, world.root, image.mpjpe, image.pa_mpjpe, image.root);
      EXPECT_EQ(world.fitted, kFrames);
      EXPECT_EQ(image.fitted, kFrames);
      // The goal on renders of the built-in character is 50 mm; with known landmarks and this noise
      // (about 31 mm per landmark in 3D) the world fit must be well under it.
      EXPECT_LT(world.pa_mpjpe, 40.0) << c.name << " " << yaw;
      EXPECT_LT(world.mpjpe, 60.0) << c.name << " " << yaw;
      // The hips 4 m from the camera: their depth follows the person's size, measured on noisy landmarks.
      EXPECT_LT(world.root, 250.0) << c.name << " " << yaw;
      // 2D only: depth comes from bone lengths alone; a limb swinging towards or away from the camera looks
      // the same (what is measured is reported; the bound only catches a broken fit).
      EXPECT_LT(image.pa_mpjpe, 150.0) << c.name << " " << yaw;
      world_sum += world.pa_mpjpe;
      image_sum += image.pa_mpjpe;
      ++count;
    }
  }
  std::printf("figure: mean PA-MPJPE: world %.1f mm, 2D %.1f mm\n", world_sum / count, image_sum / count);
}

// Contacts found on the fitted Bandai walk and the locked feet holding still during them.
TEST(CaptureEvaluation, FeetLockedDuringContacts) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const std::vector<Pose> truth =
      retargeted("bvh/bandai-locomotion/dataset-2_walk_normal_001.bvh", 0.5, testing::kAddressSanitizer ? 50 : 75);
  const SyntheticView view = testing::orbit_view(target().rig, mean_hips(truth), 70.0, 450.0);
  const SyntheticNoise noise{.world_offset_metres = 0.015,
                             .world_jitter_metres = 0.01,
                             .image_offset_pixels = 2.0,
                             .image_jitter_pixels = 1.5,
                             .seed = 12};
  const LandmarkFitRig& rig = target().rig;
  for (bool lock : {false, true}) {
    LandmarkFitOptions options;
    options.lock_feet = lock;
    LandmarkFitResult fit;
    testing::fit_synthetic(rig, truth, view, noise, true, options, &fit);
    double sliding = 0.0;
    int frames = 0, contacts = 0;
    for (std::size_t f = 1; f < fit.poses.size(); ++f)
      for (int side = 0; side < 2; ++side) {
        if (!fit.frames[f].contacts[side]) continue;
        ++contacts;
        if (!fit.frames[f - 1].contacts[side]) continue;
        const auto foot = [&](std::size_t k) {
          std::vector<Transform> model(static_cast<std::size_t>(rig.skeleton->joint_count()));
          LocalToModelJob{rig.skeleton, &*fit.poses[k], Transform::Identity(), model}.run();
          return Eigen::Vector3d(model[static_cast<std::size_t>(rig.feet[side])].translation());
        };
        sliding += (foot(f) - foot(f - 1)).norm() * 30.0;
        ++frames;
      }
    ASSERT_GT(frames, 20);
    const double speed = sliding / frames;  // cm/s
    std::printf("figure: Bandai walk, feet %s: %d contact frames, feet moving %.2f cm/s during contacts\n",
                lock ? "locked" : "free", contacts, speed);
    if (lock) {
      EXPECT_LT(speed, 3.0);
    } else {
      EXPECT_GT(speed, 10.0);
    }
  }
}

}  // namespace
}  // namespace marionette
