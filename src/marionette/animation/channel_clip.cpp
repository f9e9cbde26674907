#include "marionette/animation/channel_clip.hpp"

#include <algorithm>

#include "marionette/math/euler.hpp"

namespace marionette {

bool channel_row_at(const Skeleton& skeleton, const ChannelClip& clip, double time, WrapMode wrap,
                    std::span<double> row) {
  if (clip.frame_count <= 0 || !clip.fits(skeleton) || row.size() != static_cast<std::size_t>(clip.channel_count()))
    return false;
  const FramePosition at = frame_position(time, clip.frame_time, clip.frame_count, wrap);
  const auto a = clip.frame(at.frame);
  std::copy(a.begin(), a.end(), row.begin());
  if (at.alpha == 0.0) return true;
  const auto b = clip.frame(at.frame + 1);
  for (int i = 0; i < skeleton.joint_count(); ++i) {
    const std::span<const Channel> channels = clip.layout.channels(i);
    const int first = clip.layout.offset(i);
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const std::size_t k = first + c;
      const double target = is_rotation(channels[c]) ? unwrap_angle(b[k], a[k], 360.0) : b[k];
      row[k] = (1.0 - at.alpha) * a[k] + at.alpha * target;
    }
  }
  return true;
}

}  // namespace marionette
