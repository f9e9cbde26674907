#include "marionette/animation/channel_animation.hpp"
#include "marionette/math/transform.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace marionette {
namespace {

using C = Channel;

// One root with position and ZYX rotation channels; the motion is given row by row.
struct Fixture {
  Skeleton skeleton;
  ChannelClip clip;
  Fixture(const std::vector<std::vector<double>>& rows, double frame_time = 0.1) {
    skeleton.add_joint({"root", -1, Eigen::Vector3d::Zero()});
    clip.layout = ChannelLayout({{C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Yrotation, C::Xrotation}});
    clip.frame_time = frame_time;
    clip.frame_count = static_cast<int>(rows.size());
    for (const auto& r : rows) clip.values.insert(clip.values.end(), r.begin(), r.end());
  }
  Pose sample(double time, WrapMode wrap = WrapMode::Clamp) const {
    const ChannelAnimation animation = ChannelAnimationBuilder{}(skeleton, clip);
    Pose pose(1);
    EXPECT_TRUE((ChannelSamplingJob{&animation, time, wrap, &pose}.run()));
    return pose;
  }
  // The course reference's in-between pose: the Euler values interpolated, then turned into a rotation.
  Pose sample_euler(double time, WrapMode wrap = WrapMode::Clamp) const {
    std::vector<double> row(static_cast<std::size_t>(clip.channel_count()));
    EXPECT_TRUE(channel_row_at(skeleton, clip, time, wrap, row));
    Pose pose(1);
    pose_from_channels(skeleton, clip.layout, row, pose);
    return pose;
  }
};

Eigen::Quaterniond about_z(double degrees) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * kDegreesToRadians, Eigen::Vector3d::UnitZ()));
}

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return a.angularDistance(b); }

TEST(FramePosition, ClampAndLoop) {
  EXPECT_EQ(frame_position(0.25, 0.1, 5, WrapMode::Clamp).frame, 2);
  EXPECT_NEAR(frame_position(0.25, 0.1, 5, WrapMode::Clamp).alpha, 0.5, 1e-12);
  EXPECT_EQ(frame_position(-3.0, 0.1, 5, WrapMode::Clamp).frame, 0);
  const FramePosition end = frame_position(10.0, 0.1, 5, WrapMode::Clamp);
  EXPECT_EQ(end.frame, 4);
  EXPECT_EQ(end.alpha, 0.0);
  const FramePosition looped = frame_position(0.45, 0.1, 5, WrapMode::Loop);  // duration 0.4
  EXPECT_EQ(looped.frame, 0);
  EXPECT_NEAR(looped.alpha, 0.5, 1e-9);
  const FramePosition negative = frame_position(-0.05, 0.1, 5, WrapMode::Loop);
  EXPECT_EQ(negative.frame, 3);
  EXPECT_NEAR(negative.alpha, 0.5, 1e-9);
  EXPECT_EQ(frame_position(1.0, 0.1, 1, WrapMode::Loop).frame, 0);
  EXPECT_EQ(frame_position(std::nan(""), 0.1, 5, WrapMode::Loop).frame, 0);
}

TEST(ChannelSampling, FramesAreHitExactly) {
  const Fixture f({{1, 2, 3, 10, 20, 30}, {4, 5, 6, 40, 50, 60}});
  const Pose p = f.sample(0.1);
  EXPECT_TRUE(p.translations[0].isApprox(Eigen::Vector3d(4, 5, 6)));
  const Eigen::Quaterniond expected = Eigen::AngleAxisd(40 * kDegreesToRadians, Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(50 * kDegreesToRadians, Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(60 * kDegreesToRadians, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(angle_between(p.rotations[0], expected), 0.0, 1e-12);
}

TEST(ChannelSampling, SlerpBetweenFramesAndLerpForTranslations) {
  const Fixture f({{0, 0, 0, 10, 20, 30}, {10, 20, 30, -50, 70, 5}});
  const ChannelAnimation animation = ChannelAnimationBuilder{}(f.skeleton, f.clip);
  for (double alpha : {0.1, 0.25, 0.5, 0.9}) {
    const Pose p = f.sample(alpha * 0.1);
    const Eigen::Quaterniond a = animation.rotation(0, 0), b = animation.rotation(1, 0);
    EXPECT_NEAR(angle_between(p.rotations[0], a.slerp(alpha, b)), 0.0, 1e-12);
    EXPECT_TRUE(p.translations[0].isApprox(alpha * Eigen::Vector3d(10, 20, 30), 1e-12));
    EXPECT_NEAR(p.rotations[0].norm(), 1.0, 1e-12);
  }
}

TEST(ChannelSampling, TakesTheShortestPathAcrossTheHalfTurn) {
  // 170 degrees to -170 degrees about z is 20 degrees through 180, not 340 through 0.
  const Fixture f({{0, 0, 0, 170, 0, 0}, {0, 0, 0, -170, 0, 0}});
  const Pose mid = f.sample(0.05);
  EXPECT_NEAR(angle_between(mid.rotations[0], about_z(180)), 0.0, 1e-12);
  const ChannelAnimation animation = ChannelAnimationBuilder{}(f.skeleton, f.clip);
  EXPECT_GE(animation.rotation(0, 0).dot(animation.rotation(1, 0)), 0.0);
}

TEST(ChannelSampling, LoopWrapsAtTheLastFrame) {
  const Fixture f({{0, 0, 0, 0, 0, 0}, {1, 0, 0, 30, 0, 0}, {2, 0, 0, 60, 0, 0}});
  const Pose wrapped = f.sample(0.2 + 0.05, WrapMode::Loop);
  const Pose start = f.sample(0.05, WrapMode::Loop);
  EXPECT_TRUE(wrapped.translations[0].isApprox(start.translations[0], 1e-9));
  EXPECT_NEAR(angle_between(wrapped.rotations[0], start.rotations[0]), 0.0, 1e-9);
  const Pose clamped = f.sample(0.25, WrapMode::Clamp);
  EXPECT_TRUE(clamped.translations[0].isApprox(Eigen::Vector3d(2, 0, 0)));
}

TEST(ChannelRowAt, UnwrapsAnglesToTheNearestTurn) {
  const Fixture f({{0, 0, 0, 179, 0, 0}, {0, 0, 0, -179, 0, 0}});
  const Pose mid = f.sample_euler(0.05);
  EXPECT_NEAR(angle_between(mid.rotations[0], about_z(180)), 0.0, 1e-12);
}

TEST(ChannelRowAt, InterpolatesChannelsLinearly) {
  const Fixture f({{0, 0, 0, 0, 0, 0}, {2, 4, 6, 40, 0, 0}});
  const Pose p = f.sample_euler(0.025);
  EXPECT_TRUE(p.translations[0].isApprox(Eigen::Vector3d(0.5, 1, 1.5), 1e-12));
  EXPECT_NEAR(angle_between(p.rotations[0], about_z(10)), 0.0, 1e-12);
}

TEST(ChannelSampling, ValidateRejectsMismatches) {
  const Fixture f({{0, 0, 0, 0, 0, 0}});
  const ChannelAnimation animation = ChannelAnimationBuilder{}(f.skeleton, f.clip);
  Pose wrong(3);
  EXPECT_FALSE((ChannelSamplingJob{&animation, 0.0, WrapMode::Clamp, &wrong}.run()));
  EXPECT_FALSE((ChannelSamplingJob{nullptr, 0.0, WrapMode::Clamp, &wrong}.validate()));
  ChannelClip bad = f.clip;
  bad.layout = ChannelLayout({{C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Yrotation}});
  EXPECT_THROW(ChannelAnimationBuilder{}(f.skeleton, bad), std::invalid_argument);
  std::vector<double> row(6);
  EXPECT_FALSE(channel_row_at(f.skeleton, bad, 0.0, WrapMode::Clamp, row));
  std::vector<double> short_row(5);
  EXPECT_FALSE(channel_row_at(f.skeleton, f.clip, 0.0, WrapMode::Clamp, short_row));
}

}  // namespace
}  // namespace marionette
