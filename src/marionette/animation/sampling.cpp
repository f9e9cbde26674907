#include "marionette/animation/sampling.hpp"

#include <algorithm>
#include <cmath>

namespace marionette {

FramePosition frame_position(double time, double frame_time, int frame_count, WrapMode wrap) {
  if (frame_count <= 1 || !(frame_time > 0.0) || !std::isfinite(time)) return {};
  const double duration = (frame_count - 1) * frame_time;
  double t = time;
  if (wrap == WrapMode::Loop) {
    t = std::fmod(t, duration);
    if (t < 0.0) t += duration;
  }
  t = std::clamp(t, 0.0, duration);
  const double x = t / frame_time;
  const int last_segment = frame_count - 2;
  const int frame = std::min(static_cast<int>(x), last_segment);
  const double alpha = std::clamp(x - frame, 0.0, 1.0);
  if (alpha >= 1.0) return {frame + 1, 0.0};
  return {frame, alpha};
}

}  // namespace marionette
