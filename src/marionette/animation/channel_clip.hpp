#pragma once
// Motion as a BVH stores it: per frame, one value per skeleton channel (degrees and file units).
// This is the editable, exportable form; Animation is the runtime form built from it.
#include <span>
#include <string>
#include <vector>

namespace marionette {

struct ChannelClip {
  std::string name;
  double frame_time = 1.0 / 30.0;  // seconds
  int frame_count = 0;
  int channel_count = 0;
  std::vector<double> values;      // frame-major: frame_count * channel_count

  std::span<const double> frame(int f) const {
    return std::span<const double>(values).subspan(static_cast<std::size_t>(f) * channel_count, channel_count);
  }
  std::span<double> frame(int f) {
    return std::span<double>(values).subspan(static_cast<std::size_t>(f) * channel_count, channel_count);
  }
  // Time of the last frame; a looping clip wraps there.
  double duration() const { return frame_count > 1 ? (frame_count - 1) * frame_time : 0.0; }
};

}  // namespace marionette
