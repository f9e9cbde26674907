#include "marionette/animation/bake.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "marionette/animation/track_animation.hpp"
#include "support/pose_keys.hpp"

namespace marionette {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::Vector4d;
using namespace marionette::testing;

TEST(Bake, TrackClipMatchesTheKeysAtItsSamplesAndInBetween) {
  const Skeleton s = three_joints();
  const RawPoseKeys c = big_moves(s);
  for (TrackInterpolation interpolation : {TrackInterpolation::Linear, TrackInterpolation::CubicSpline}) {
    const RawTrackClip k = keys_to_track_clip(s, c, 30.0, interpolation);
    EXPECT_EQ(validate_track_clip(k, s.joint_count()), "");
    EXPECT_DOUBLE_EQ(k.duration, 4.0);
    const TrackAnimation animation = TrackAnimationBuilder{}(s, k);
    Pose p(s.joint_count());
    for (double t = 0.0; t <= 4.0; t += 0.01) {
      TrackSamplingJob{&animation, t, WrapMode::Clamp, &p}.run();
      const Pose expected = sample(s, c, t);
      const bool on_sample = std::abs(t * 30.0 - std::round(t * 30.0)) < 1e-9;
      const double tolerance = on_sample ? 1e-9 : interpolation == TrackInterpolation::CubicSpline ? 2e-4 : 2e-2;
      for (int j = 0; j < s.joint_count(); ++j)
        EXPECT_LT(rotation_distance(p.rotations[j], expected.rotations[j]), tolerance) << t << " " << j;
    }
  }
}

TEST(Bake, ClipToKeysFollowsTheClip) {
  const Skeleton s = three_joints();
  const RawPoseKeys c = big_moves(s);
  const Clip clip{keys_to_track_clip(s, c, 30.0, TrackInterpolation::Linear)};
  const RawPoseKeys keys = keys_from_clip(s, clip, 10.0, false);
  EXPECT_EQ(keys.keys.size(), 41u);
  EXPECT_DOUBLE_EQ(keys.length, 4.0);
  for (const PoseKey& key : keys.keys)
    EXPECT_LT(rotation_distance(key.pose.rotations[1], sample(s, c, key.time).rotations[1]), 1e-9);
}

// The cubic tangents are the curve's one-sided derivatives: against differences of the keys' own curve a
// step to either side of each sample.
TEST(Bake, CubicTangentsAreTheCurvesOneSidedDerivatives) {
  const Skeleton s = three_joints();
  for (bool loop : {false, true}) {
    RawPoseKeys c = big_moves(s);
    c.loop = loop;
    c.keys[2].interpolation = KeyInterpolation::Linear;
    c.keys[3].ease_in = true;
    const RawTrackClip k = keys_to_track_clip(s, c, 30.0, TrackInterpolation::CubicSpline);
    const double h = 1e-6;
    for (std::size_t i = 0; i < k.joints[0].rotation.times.size(); ++i) {
      const double t = k.joints[0].rotation.times[i];
      const Pose at = sample(s, c, t), after = sample(s, c, t + h), before = sample(s, c, t - h);
      for (int j = 0; j < s.joint_count(); ++j) {
        const RawJointTracks& tracks = k.joints[static_cast<std::size_t>(j)];
        const Vector3d move_in = (at.translations[j] - before.translations[j]) / h;
        const Vector3d move_out = (after.translations[j] - at.translations[j]) / h;
        const double scale = 1.0 + move_in.norm() + move_out.norm();
        // Looping, the first sample's in-tangent comes from the end of the cycle: sampling before 0 wraps too.
        EXPECT_LT((tracks.translation.values[3 * i] - move_in).norm(), 1e-4 * scale) << t << " " << j;
        EXPECT_LT((tracks.translation.values[3 * i + 2] - move_out).norm(), 1e-4 * scale) << t << " " << j;
        const Quaterniond& q = tracks.rotation.values[3 * i + 1];
        const auto aligned = [&q](const Quaterniond& r) {
          return r.dot(q) < 0.0 ? Vector4d(-r.coeffs()) : Vector4d(r.coeffs());
        };
        const Vector4d turn_in = (q.coeffs() - aligned(before.rotations[j])) / h;
        const Vector4d turn_out = (aligned(after.rotations[j]) - q.coeffs()) / h;
        const double turn_scale = 1.0 + turn_in.norm() + turn_out.norm();
        EXPECT_LT((tracks.rotation.values[3 * i].coeffs() - turn_in).norm(), 1e-4 * turn_scale) << t << " " << j;
        EXPECT_LT((tracks.rotation.values[3 * i + 2].coeffs() - turn_out).norm(), 1e-4 * turn_scale) << t << " " << j;
      }
    }
  }
}

}  // namespace
}  // namespace marionette
