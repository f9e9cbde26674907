#include "marionette/animation/keyframe_sampling.hpp"

#include <numbers>

#include <gtest/gtest.h>

#include "marionette/animation/clip.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

Skeleton two_joints() {
  Skeleton s;
  Joint root{"root", -1, {0, 1, 0}, {}};
  root.rest_rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
  s.add_joint(root);
  s.add_joint({"child", 0, {0, 2, 0}, {}});
  return s;
}

KeyframeClip clip_for(const Skeleton& s) {
  KeyframeClip c;
  c.name = "test";
  c.joints.resize(s.joint_count());
  return c;
}

Pose sample(const Skeleton& s, const KeyframeClip& c, double t, WrapMode wrap = WrapMode::Clamp) {
  Pose p(s.joint_count());
  EXPECT_TRUE((KeyframeSamplingJob{&s, &c, t, wrap, &p}.run()));
  return p;
}

TEST(KeyframeSampling, StepLinearAndClampAtTheEnds) {
  const Skeleton s = two_joints();
  KeyframeClip c = clip_for(s);
  c.duration = 2.0;
  c.joints[1].translation = {Interpolation::Linear, {0.0, 2.0}, {{0, 0, 0}, {4, 0, 0}}};
  EXPECT_TRUE(sample(s, c, 0.5).translations[1].isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(sample(s, c, -1.0).translations[1].isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(sample(s, c, 9.0).translations[1].isApprox(Eigen::Vector3d(4, 0, 0)));
  c.joints[1].translation.interpolation = Interpolation::Step;
  EXPECT_TRUE(sample(s, c, 1.99).translations[1].isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(sample(s, c, 2.0).translations[1].isApprox(Eigen::Vector3d(4, 0, 0)));
}

TEST(KeyframeSampling, JointsWithoutTracksKeepTheirRestTransform) {
  const Skeleton s = two_joints();
  const KeyframeClip c = clip_for(s);
  const Pose p = sample(s, c, 0.3);
  EXPECT_TRUE(p.rotations[0].isApprox(s.joint(0).rest_rotation));
  EXPECT_TRUE(p.translations[1].isApprox(Eigen::Vector3d(0, 2, 0)));
  EXPECT_TRUE(p.scales.empty());
}

TEST(KeyframeSampling, CubicSplineIsGltfsHermite) {
  const Skeleton s = two_joints();
  KeyframeClip c = clip_for(s);
  c.duration = 2.0;
  // Zero tangents: smoothstep between the values.
  c.joints[1].translation = {Interpolation::CubicSpline, {0.0, 2.0},
                             {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 0, 0}}};
  EXPECT_NEAR(sample(s, c, 0.5).translations[1].x(), 3 * 0.0625 - 2 * 0.015625, 1e-12);
  // Tangent 1 per second at both ends, values 0 and 2 over 2 s: the straight line.
  c.joints[1].translation.values = {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 0}};
  for (double t : {0.25, 0.5, 1.0, 1.7}) EXPECT_NEAR(sample(s, c, t).translations[1].x(), t, 1e-12);
}

TEST(KeyframeSampling, RotationsSlerpAndCubicSplinesStayUnit) {
  const Skeleton s = two_joints();
  KeyframeClip c = clip_for(s);
  c.duration = 1.0;
  const Eigen::Quaterniond a = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond b(Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ()));
  c.joints[1].rotation = {Interpolation::Linear, {0.0, 1.0}, {a, b}};
  EXPECT_NEAR(a.angularDistance(sample(s, c, 0.25).rotations[1]), 0.5, 1e-12);
  const Eigen::Quaterniond zero(0, 0, 0, 0);
  c.joints[1].rotation = {Interpolation::CubicSpline, {0.0, 1.0}, {zero, a, zero, zero, b, zero}};
  const Pose p = sample(s, c, 0.5);
  EXPECT_NEAR(p.rotations[1].norm(), 1.0, 1e-12);
  EXPECT_NEAR(a.angularDistance(p.rotations[1]), 1.0, 1e-9);  // symmetric: half way
}

TEST(KeyframeSampling, LoopWrapsAtTheDuration) {
  const Skeleton s = two_joints();
  KeyframeClip c = clip_for(s);
  c.duration = 1.0;
  c.joints[0].translation = {Interpolation::Linear, {0.0, 1.0}, {{0, 0, 0}, {1, 0, 0}}};
  EXPECT_NEAR(sample(s, c, 2.25, WrapMode::Loop).translations[0].x(), 0.25, 1e-12);
  EXPECT_NEAR(sample(s, c, -0.25, WrapMode::Loop).translations[0].x(), 0.75, 1e-12);
}

TEST(KeyframeSampling, ScaleTracksScaleForwardKinematics) {
  const Skeleton s = two_joints();
  KeyframeClip c = clip_for(s);
  c.duration = 1.0;
  c.joints[0].scale = {Interpolation::Step, {0.0}, {{2, 2, 2}}};
  const Pose p = sample(s, c, 0.0);
  ASSERT_EQ(p.scales.size(), 2u);
  std::vector<Transform> model(2);
  ASSERT_TRUE((LocalToModelJob{&s, &p, Transform::Identity(), model}.run()));
  // The child's offset (0,2,0) is scaled by the root's 2 and turned by its rest rotation about y.
  EXPECT_TRUE(model[1].translation().isApprox(Eigen::Vector3d(0, 1 + 4, 0), 1e-12));
  EXPECT_NEAR(model[0].linear().col(0).norm(), 2.0, 1e-12);
}

TEST(KeyframeSampling, ValidationNamesTheProblem) {
  const Skeleton s = two_joints();
  KeyframeClip c = clip_for(s);
  EXPECT_EQ(validate_keyframe_clip(c, 2), "");
  c.joints[1].translation = {Interpolation::CubicSpline, {0.0, 1.0}, {{0, 0, 0}}};
  EXPECT_NE(validate_keyframe_clip(c, 2).find("joint 1 translation track: 1 values for 2 keys"), std::string::npos);
  c.joints[1].translation = {Interpolation::Linear, {1.0, 0.5}, {{0, 0, 0}, {0, 0, 0}}};
  EXPECT_NE(validate_keyframe_clip(c, 2).find("not finite and increasing"), std::string::npos);
  EXPECT_NE(validate_keyframe_clip(c, 3).find("tracks for 2 joints"), std::string::npos);
}

TEST(ClipPlayer, PlaysBothKinds) {
  const Skeleton s = two_joints();
  KeyframeClip k = clip_for(s);
  k.duration = 1.0;
  k.joints[0].translation = {Interpolation::Linear, {0.0, 1.0}, {{0, 0, 0}, {2, 0, 0}}};
  const Clip keyed{k};
  EXPECT_EQ(keyed.name(), "test");
  EXPECT_DOUBLE_EQ(keyed.duration(), 1.0);
  Pose p(2);
  ASSERT_TRUE(ClipPlayer(s, keyed).sample(0.5, WrapMode::Clamp, p));
  EXPECT_NEAR(p.translations[0].x(), 1.0, 1e-12);

  Skeleton bvh;
  bvh.add_joint({"r", -1, Eigen::Vector3d::Zero(), {Channel::Xposition}});
  ChannelClip channels;
  channels.name = "walk";
  channels.frame_time = 0.5;
  channels.frame_count = 2;
  channels.channel_count = 1;
  channels.values = {0.0, 4.0};
  const Clip sampled{channels};
  Pose q(1);
  ASSERT_TRUE(ClipPlayer(bvh, sampled).sample(0.25, WrapMode::Clamp, q));
  EXPECT_NEAR(q.translations[0].x(), 2.0, 1e-12);
  EXPECT_FALSE(ClipPlayer(bvh, sampled).sample(0.25, WrapMode::Clamp, p));
}

}  // namespace
}  // namespace marionette
