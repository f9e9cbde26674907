#pragma once
// Motion as a BVH stores it: per frame, one value per channel of the file's layout (degrees and file units).
// The clip carries that layout, so a BVH file's motion says which joint and channel each value is.
// This is the editable, exportable form; ChannelAnimationBuilder (channel_animation.hpp) builds the runtime
// form that is sampled.
#include <span>
#include <string>
#include <vector>

#include "marionette/animation/sampling.hpp"
#include "marionette/skeleton/channel_layout.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

struct ChannelClip {
  std::string name;
  ChannelLayout layout;            // per joint of the skeleton it plays on, its channels in row order
  double frame_time = 1.0 / 30.0;  // seconds
  int frame_count = 0;
  std::vector<double> values;  // frame-major: frame_count * channel_count()

  int channel_count() const { return layout.channel_count(); }
  // Whether the layout has one entry per joint of `skeleton` and `values` holds frame_count rows.
  bool fits(const Skeleton& skeleton) const {
    return layout.joint_count() == skeleton.joint_count() &&
           values.size() == static_cast<std::size_t>(frame_count) * static_cast<std::size_t>(channel_count());
  }

  std::span<const double> frame(int f) const {
    return std::span<const double>(values).subspan(static_cast<std::size_t>(f) * channel_count(), channel_count());
  }
  std::span<double> frame(int f) {
    return std::span<double>(values).subspan(static_cast<std::size_t>(f) * channel_count(), channel_count());
  }
  // Time of the last frame; a looping clip wraps there.
  double duration() const { return frame_count > 1 ? (frame_count - 1) * frame_time : 0.0; }
};

// The motion row at `time` as the course reference plays BVH, for parity with it: each value interpolated
// linearly between the two frames around it, a rotation angle towards the next frame's unwrapped to the
// nearest turn; pose_from_channels turns the row into the reference's pose (playback slerps instead:
// ChannelSamplingJob). Returns false, writing nothing, when the clip has no frames, does not fit the skeleton
// or `row` is not one value per channel.
bool channel_row_at(const Skeleton& skeleton, const ChannelClip& clip, double time, WrapMode wrap,
                    std::span<double> row);

}  // namespace marionette
