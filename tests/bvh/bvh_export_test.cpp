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
  const ChannelLayout layout = three_joints_layout();
  const Skeleton bvh = bvh_export_skeleton(s);
  const ChannelLayout bvh_layout = bvh_export_layout(s, &layout, c);
  const auto channels = [](const ChannelLayout& l, int j) {
    return std::vector<Channel>(l.channels(j).begin(), l.channels(j).end());
  };
  // Root and arm keep their channels; the hand gets XYZ rotations (its editing order), and no positions, as it
  // never moves.
  EXPECT_EQ(channels(bvh_layout, 0), channels(layout, 0));
  EXPECT_EQ(channels(bvh_layout, 1), channels(layout, 1));
  EXPECT_EQ(channels(bvh_layout, 2), (std::vector<Channel>{C::Xrotation, C::Yrotation, C::Zrotation}));
  // Without a layout (glTF): XYZ rotations everywhere, positions on the root.
  const ChannelLayout gltf_layout = bvh_export_layout(s, nullptr, c);
  EXPECT_EQ(channels(gltf_layout, 0),
            (std::vector<Channel>{C::Xposition, C::Yposition, C::Zposition, C::Xrotation, C::Yrotation, C::Zrotation}));
  EXPECT_EQ(channels(gltf_layout, 1), (std::vector<Channel>{C::Xrotation, C::Yrotation, C::Zrotation}));
  const double fps = 30.0;
  const ChannelClip clip = keys_to_channel_clip(s, c, bvh_layout, fps);
  EXPECT_EQ(clip.layout, bvh_layout);
  EXPECT_EQ(clip.frame_count, 121);
  Pose from_channels(s.joint_count());
  for (int f = 0; f < clip.frame_count; ++f) {
    pose_from_channels(bvh, clip.layout, clip.frame(f), from_channels);
    const Pose sampled = sample(s, c, f / fps);
    for (int j = 0; j < s.joint_count(); ++j) {
      EXPECT_LT(rotation_distance(from_channels.rotations[j], sampled.rotations[j]), 1e-9) << f << " " << j;
      EXPECT_LT((from_channels.translations[j] - sampled.translations[j]).norm(), 1e-12) << f << " " << j;
    }
    for (int ch = 0; f > 0 && ch < clip.channel_count(); ++ch)
      EXPECT_LT(std::abs(clip.frame(f)[ch] - clip.frame(f - 1)[ch]), 60.0) << "frame " << f << " channel " << ch;
  }
}

}  // namespace
}  // namespace marionette
