#pragma once
// What sampling a clip of any kind at a time shares: how the time wraps, and where it falls between frames.
namespace marionette {

enum class WrapMode { Clamp, Loop };

// Where a time falls between two frames: frame `frame`, then `alpha` in [0, 1) of the way to frame + 1.
struct FramePosition {
  int frame = 0;
  double alpha = 0.0;
};
FramePosition frame_position(double time, double frame_time, int frame_count, WrapMode wrap);

}  // namespace marionette
