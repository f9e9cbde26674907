// retarget_clip_by_name and tracks_from_channels on small skeletons made here.
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/animation/retarget.hpp"
#include "marionette/animation/sampling.hpp"
#include "marionette/math/transform.hpp"
#include "support/joints.hpp"

namespace marionette {
namespace {

using testing::joint;

// Root -> Arm -> Hand.
Skeleton bvh_arm() {
  Skeleton s;
  s.add_joint(joint("Root", -1, {0, 0, 0}));
  s.add_joint(joint("Arm", 0, {10, 0, 0}));
  s.add_joint(joint("Hand", 1, {5, 0, 0}));
  return s;
}

// On bvh_arm: Root has 6 channels, Arm a Z rotation, Hand none.
ChannelClip two_frames() {
  ChannelClip c;
  c.name = "wave";
  c.layout = ChannelLayout({{Channel::Xposition, Channel::Yposition, Channel::Zposition, Channel::Zrotation,
                             Channel::Xrotation, Channel::Yrotation},
                            {Channel::Zrotation},
                            {}});
  c.frame_time = 0.5;
  c.frame_count = 2;
  c.values = {0, 0, 0, 0,  0, 0, 0,  //
              1, 2, 3, 90, 0, 0, 45};
  return c;
}

TEST(TracksFromChannels, OneKeyPerFrameOnTheChannelsThere) {
  const RawTrackClip k = tracks_from_channels(bvh_arm(), two_frames());
  EXPECT_EQ(k.name, "wave");
  EXPECT_EQ(k.duration, 0.5);
  ASSERT_EQ(k.joints.size(), 3u);
  EXPECT_EQ(k.joints[0].translation.times, (std::vector<double>{0.0, 0.5}));
  EXPECT_TRUE(k.joints[0].translation.values[1].isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_LT(k.joints[0].rotation.values[1].angularDistance(
                Eigen::Quaterniond(Eigen::AngleAxisd(90 * kDegreesToRadians, Eigen::Vector3d::UnitZ()))),
            1e-12);
  EXPECT_TRUE(k.joints[1].translation.empty());  // no position channels: the OFFSET stays
  EXPECT_EQ(k.joints[1].rotation.values.size(), 2u);
  EXPECT_TRUE(k.joints[2].rotation.empty());
  EXPECT_TRUE(k.joints[2].translation.empty());
  EXPECT_TRUE(k.joints[0].scale.empty());
}

TEST(RetargetByName, CopiesTracksToTheJointsOfTheSameName) {
  // The target has the arm's joints in another order, one joint more and none of the channels.
  Skeleton target;
  target.add_joint(joint("Scene", -1, {0, 0, 0}));
  target.add_joint(joint("Root", 0, {0, 0, 0}));
  target.add_joint(joint("Prop", 0, {7, 7, 7}));
  target.add_joint(joint("Arm", 1, {20, 0, 0}));
  const RetargetedClip r = retarget_clip_by_name(bvh_arm(), Clip{two_frames()}, target);
  EXPECT_EQ(r.matched_joints, 2);
  ASSERT_EQ(r.clip.joints.size(), 4u);
  EXPECT_TRUE(r.clip.joints[0].rotation.empty());
  EXPECT_TRUE(r.clip.joints[2].translation.empty());
  EXPECT_EQ(r.clip.joints[1].translation.values.size(), 2u);
  EXPECT_EQ(r.clip.joints[3].rotation.values.size(), 2u);
  EXPECT_TRUE(r.clip.joints[3].translation.empty());  // the target's own arm length stays
  EXPECT_EQ(r.clip.duration, 0.5);
  EXPECT_TRUE(validate_track_clip(r.clip, target.joint_count()).empty());
}

TEST(RetargetByName, TrackClipsCopyAsTheyAre) {
  const Skeleton source = bvh_arm();
  RawTrackClip k;
  k.name = "k";
  k.duration = 2.0;
  k.joints.resize(3);
  k.joints[2].scale = {TrackInterpolation::Step, {0.0, 2.0}, {Eigen::Vector3d::Ones(), Eigen::Vector3d::Constant(2)}};
  const RetargetedClip r = retarget_clip_by_name(source, Clip{k}, source);
  EXPECT_EQ(r.matched_joints, 3);
  EXPECT_EQ(r.clip.joints[2].scale.interpolation, TrackInterpolation::Step);
  EXPECT_EQ(r.clip.joints[2].scale.values, k.joints[2].scale.values);
}

TEST(RetargetByName, RejectsAClipOfAnotherSkeleton) {
  RawTrackClip k;
  k.joints.resize(1);
  EXPECT_THROW(retarget_clip_by_name(bvh_arm(), Clip{k}, bvh_arm()), std::invalid_argument);
}

}  // namespace
}  // namespace marionette
