#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/bvh/bvh.hpp"
#include "support/pose_keys.hpp"

namespace marionette {
namespace {

using namespace marionette::testing;
using C = Channel;

TEST(BvhExport, ChannelClipReproducesTheSampledPosesWithContinuousAngles) {
  const Skeleton s = three_joints();
  RawPoseKeys c = big_moves(s);
  const Skeleton bvh = bvh_export_skeleton(s, c);
  // Root and arm keep their channels; the hand gets XYZ rotations (its editing order), and no positions, as it
  // never moves.
  EXPECT_EQ(bvh.joint(0).channels, s.joint(0).channels);
  EXPECT_EQ(bvh.joint(1).channels, s.joint(1).channels);
  EXPECT_EQ(bvh.joint(2).channels, (std::vector<Channel>{C::Xrotation, C::Yrotation, C::Zrotation}));
  const double fps = 30.0;
  const ChannelClip clip = keys_to_channel_clip(s, c, bvh, fps);
  EXPECT_EQ(clip.frame_count, 121);
  Pose from_channels(s.joint_count());
  for (int f = 0; f < clip.frame_count; ++f) {
    pose_from_channels(bvh, clip.frame(f), from_channels);
    const Pose sampled = sample(s, c, f / fps);
    for (int j = 0; j < s.joint_count(); ++j) {
      EXPECT_LT(rotation_distance(from_channels.rotations[j], sampled.rotations[j]), 1e-9) << f << " " << j;
      EXPECT_LT((from_channels.translations[j] - sampled.translations[j]).norm(), 1e-12) << f << " " << j;
    }
    for (int ch = 0; f > 0 && ch < clip.channel_count; ++ch)
      EXPECT_LT(std::abs(clip.frame(f)[ch] - clip.frame(f - 1)[ch]), 60.0) << "frame " << f << " channel " << ch;
  }
}

}  // namespace
}  // namespace marionette
