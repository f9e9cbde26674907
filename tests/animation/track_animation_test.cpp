#include "marionette/animation/track_animation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "marionette/animation/clip.hpp"
#include "marionette/math/slerp.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

Skeleton two_joints() {
  Skeleton s;
  Joint root{"root", -1, {0, 1, 0}};
  root.rest_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
  s.add_joint(root);
  s.add_joint({"child", 0, {0, 2, 0}});
  return s;
}

RawTrackClip clip_for(const Skeleton& s) {
  RawTrackClip c;
  c.name = "test";
  c.joints.resize(s.joint_count());
  return c;
}

Pose sample(const Skeleton& s, const RawTrackClip& c, double t, WrapMode wrap = WrapMode::Clamp) {
  const TrackAnimation a = TrackAnimationBuilder{}(s, c);
  Pose p(s.joint_count());
  EXPECT_TRUE((TrackSamplingJob{&a, t, wrap, &p}.run()));
  return p;
}

TEST(TrackSampling, StepLinearAndClampAtTheEnds) {
  const Skeleton s = two_joints();
  RawTrackClip c = clip_for(s);
  c.duration = 2.0;
  c.joints[1].translation = {TrackInterpolation::Linear, {0.0, 2.0}, {{0, 0, 0}, {4, 0, 0}}};
  EXPECT_TRUE(sample(s, c, 0.5).translations[1].isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(sample(s, c, -1.0).translations[1].isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(sample(s, c, 9.0).translations[1].isApprox(Eigen::Vector3d(4, 0, 0)));
  c.joints[1].translation.interpolation = TrackInterpolation::Step;
  EXPECT_TRUE(sample(s, c, 1.99).translations[1].isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(sample(s, c, 2.0).translations[1].isApprox(Eigen::Vector3d(4, 0, 0)));
}

TEST(TrackSampling, JointsWithoutTracksKeepTheirRestTransform) {
  const Skeleton s = two_joints();
  const RawTrackClip c = clip_for(s);
  const Pose p = sample(s, c, 0.3);
  EXPECT_TRUE(p.rotations[0].isApprox(s.joint(0).rest_rotation));
  EXPECT_TRUE(p.translations[1].isApprox(Eigen::Vector3d(0, 2, 0)));
  EXPECT_TRUE(p.scales.empty());
}

TEST(TrackSampling, CubicSplineIsGltfsHermite) {
  const Skeleton s = two_joints();
  RawTrackClip c = clip_for(s);
  c.duration = 2.0;
  // Zero tangents: smoothstep between the values.
  c.joints[1].translation = {
      TrackInterpolation::CubicSpline, {0.0, 2.0}, {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 0, 0}}};
  EXPECT_NEAR(sample(s, c, 0.5).translations[1].x(), 3 * 0.0625 - 2 * 0.015625, 1e-12);
  // Tangent 1 per second at both ends, values 0 and 2 over 2 s: the straight line.
  c.joints[1].translation.values = {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 0}};
  for (double t : {0.25, 0.5, 1.0, 1.7}) EXPECT_NEAR(sample(s, c, t).translations[1].x(), t, 1e-12);
}

TEST(TrackSampling, RotationsSlerpAndCubicSplinesStayUnit) {
  const Skeleton s = two_joints();
  RawTrackClip c = clip_for(s);
  c.duration = 1.0;
  const Eigen::Quaterniond a = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond b(Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ()));
  c.joints[1].rotation = {TrackInterpolation::Linear, {0.0, 1.0}, {a, b}};
  EXPECT_NEAR(a.angularDistance(sample(s, c, 0.25).rotations[1]), 0.5, 1e-12);
  const Eigen::Quaterniond zero(0, 0, 0, 0);
  c.joints[1].rotation = {TrackInterpolation::CubicSpline, {0.0, 1.0}, {zero, a, zero, zero, b, zero}};
  const Pose p = sample(s, c, 0.5);
  EXPECT_NEAR(p.rotations[1].norm(), 1.0, 1e-12);
  EXPECT_NEAR(a.angularDistance(p.rotations[1]), 1.0, 1e-9);  // symmetric: half way
}

TEST(TrackSampling, LoopWrapsAtTheDuration) {
  const Skeleton s = two_joints();
  RawTrackClip c = clip_for(s);
  c.duration = 1.0;
  c.joints[0].translation = {TrackInterpolation::Linear, {0.0, 1.0}, {{0, 0, 0}, {1, 0, 0}}};
  EXPECT_NEAR(sample(s, c, 2.25, WrapMode::Loop).translations[0].x(), 0.25, 1e-12);
  EXPECT_NEAR(sample(s, c, -0.25, WrapMode::Loop).translations[0].x(), 0.75, 1e-12);
}

TEST(TrackSampling, ScaleTracksScaleForwardKinematics) {
  const Skeleton s = two_joints();
  RawTrackClip c = clip_for(s);
  c.duration = 1.0;
  c.joints[0].scale = {TrackInterpolation::Step, {0.0}, {{2, 2, 2}}};
  const Pose p = sample(s, c, 0.0);
  ASSERT_EQ(p.scales.size(), 2u);
  std::vector<Transform> model(2);
  ASSERT_TRUE((LocalToModelJob{&s, &p, Transform::Identity(), model}.run()));
  // The child's offset (0,2,0) is scaled by the root's 2 and turned by its rest rotation about y.
  EXPECT_TRUE(model[1].translation().isApprox(Eigen::Vector3d(0, 1 + 4, 0), 1e-12));
  EXPECT_NEAR(model[0].linear().col(0).norm(), 2.0, 1e-12);
}

TEST(TrackSampling, ValidationNamesTheProblem) {
  const Skeleton s = two_joints();
  RawTrackClip c = clip_for(s);
  EXPECT_EQ(validate_track_clip(c, 2), "");
  c.joints[1].translation = {TrackInterpolation::CubicSpline, {0.0, 1.0}, {{0, 0, 0}}};
  EXPECT_NE(validate_track_clip(c, 2).find("joint 1 translation track: 1 values for 2 keys"), std::string::npos);
  c.joints[1].translation = {TrackInterpolation::Linear, {1.0, 0.5}, {{0, 0, 0}, {0, 0, 0}}};
  EXPECT_NE(validate_track_clip(c, 2).find("not finite and increasing"), std::string::npos);
  EXPECT_NE(validate_track_clip(c, 3).find("tracks for 2 joints"), std::string::npos);
}

TEST(TrackAnimation, TracksKeyedAtTheSameTimesShareATimeline) {
  const Skeleton s = two_joints();
  RawTrackClip c = clip_for(s);
  c.duration = 1.0;
  c.joints[0].translation = {TrackInterpolation::Linear, {0.0, 1.0}, {{0, 0, 0}, {1, 0, 0}}};
  c.joints[1].translation = {TrackInterpolation::Step, {0.0, 1.0}, {{0, 0, 0}, {1, 0, 0}}};
  c.joints[1].scale = {TrackInterpolation::Linear, {0.0, 0.5}, {{1, 1, 1}, {2, 2, 2}}};
  const TrackAnimation a = TrackAnimationBuilder{}(s, c);
  EXPECT_EQ(a.track_count(), 3);
  EXPECT_EQ(a.timeline_count(), 2);
  const Pose p = sample(s, c, 0.25);
  EXPECT_NEAR(p.translations[0].x(), 0.25, 1e-15);
  EXPECT_EQ(p.translations[1].x(), 0.0);
  EXPECT_NEAR(p.scales[1].x(), 1.5, 1e-15);
}

// Evenly spaced keys are found by division, others by binary search: both find the segment the times give,
// including keys at one time and times just either side of a key.
TEST(TrackAnimation, SegmentsAreFoundExactlyForEvenAndUnevenKeys) {
  const Skeleton s = two_joints();
  for (const std::vector<double>& times : {std::vector<double>{0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7},
                                           std::vector<double>{0.0, 0.1, 0.1, 0.25, 0.3, 0.55, 0.6, 0.7},
                                           std::vector<double>{0.0, 0.01, 0.02, 0.5, 0.51, 0.52, 0.69, 0.7}}) {
    RawTrackClip c = clip_for(s);
    c.duration = times.back();
    std::vector<Eigen::Vector3d> values;
    for (std::size_t k = 0; k < times.size(); ++k) values.emplace_back(static_cast<double>(k), 0, 0);
    c.joints[0].translation = {TrackInterpolation::Linear, times, values};
    const TrackAnimation a = TrackAnimationBuilder{}(s, c);
    Pose p(2);
    for (double t = -0.05; t < 0.8; t += 0.001) {
      for (double at : {t, std::nextafter(t, -1.0), std::nextafter(t, 1.0)}) {
        ASSERT_TRUE((TrackSamplingJob{&a, at, WrapMode::Clamp, &p}.run()));
        const std::size_t next = std::upper_bound(times.begin(), times.end(), at) - times.begin();
        double expected = at <= times.front() ? 0.0 : static_cast<double>(times.size() - 1);
        if (at > times.front() && at < times.back())
          expected = static_cast<double>(next - 1) + (at - times[next - 1]) / (times[next] - times[next - 1]);
        EXPECT_NEAR(p.translations[0].x(), expected, 1e-12) << at;
      }
    }
  }
}

// The keys are put in one hemisphere at build time: the result is the raw keys' shortest-path slerp exactly,
// or its negation (the same rotation).
TEST(TrackAnimation, LinearRotationsAreTheShortestPathSlerpUpToSign) {
  const Skeleton s = two_joints();
  RawTrackClip c = clip_for(s);
  c.duration = 3.0;
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond b(Eigen::AngleAxisd(2.9, Eigen::Vector3d::UnitY()));
  const Eigen::Quaterniond d(Eigen::AngleAxisd(-2.5, Eigen::Vector3d::UnitZ()));
  const std::vector<Eigen::Quaterniond> keys = {a, Eigen::Quaterniond(-b.coeffs()), d, a};
  c.joints[1].rotation = {TrackInterpolation::Linear, {0.0, 1.0, 2.0, 3.0}, keys};
  const TrackAnimation animation = TrackAnimationBuilder{}(s, c);
  Pose p(2);
  for (double t = 0.05; t < 3.0; t += 0.1) {
    ASSERT_TRUE((TrackSamplingJob{&animation, t, WrapMode::Clamp, &p}.run()));
    const int k = static_cast<int>(t);
    const Eigen::Quaterniond expected = slerp_shortest(keys[k], keys[k + 1], t - k);
    const Eigen::Vector4d got = p.rotations[1].coeffs();
    EXPECT_TRUE(got == expected.coeffs() || got == -expected.coeffs()) << t;
  }
}

TEST(TrackAnimation, BuildingAClipThatDoesNotFitThrows) {
  const Skeleton s = two_joints();
  RawTrackClip c = clip_for(s);
  c.joints[0].rotation = {TrackInterpolation::CubicSpline, {0.0}, {Eigen::Quaterniond::Identity()}};
  EXPECT_THROW(TrackAnimationBuilder{}(s, c), std::invalid_argument);
  c.joints.pop_back();
  c.joints[0].rotation = {};
  EXPECT_THROW(TrackAnimationBuilder{}(s, c), std::invalid_argument);
  const TrackAnimation a;
  Pose p(2);
  EXPECT_FALSE((TrackSamplingJob{&a, 0.0, WrapMode::Clamp, &p}.run()));
}

TEST(ClipPlayer, PlaysBothKinds) {
  const Skeleton s = two_joints();
  RawTrackClip k = clip_for(s);
  k.duration = 1.0;
  k.joints[0].translation = {TrackInterpolation::Linear, {0.0, 1.0}, {{0, 0, 0}, {2, 0, 0}}};
  const Clip keyed{k};
  EXPECT_EQ(keyed.name(), "test");
  EXPECT_DOUBLE_EQ(keyed.duration(), 1.0);
  Pose p(2);
  ASSERT_TRUE(ClipPlayer(s, keyed).sample(0.5, WrapMode::Clamp, p));
  EXPECT_NEAR(p.translations[0].x(), 1.0, 1e-12);

  Skeleton bvh;
  bvh.add_joint({"r", -1, Eigen::Vector3d::Zero()});
  ChannelClip channels;
  channels.name = "walk";
  channels.frame_time = 0.5;
  channels.frame_count = 2;
  channels.layout = ChannelLayout({{Channel::Xposition}});
  channels.values = {0.0, 4.0};
  const Clip sampled{channels};
  Pose q(1);
  ASSERT_TRUE(ClipPlayer(bvh, sampled).sample(0.25, WrapMode::Clamp, q));
  EXPECT_NEAR(q.translations[0].x(), 2.0, 1e-12);
  EXPECT_FALSE(ClipPlayer(bvh, sampled).sample(0.25, WrapMode::Clamp, p));
}

}  // namespace
}  // namespace marionette
