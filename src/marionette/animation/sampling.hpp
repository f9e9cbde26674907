#pragma once
// Sampling a clip at any time into a Pose.
#include "marionette/animation/animation.hpp"
#include "marionette/animation/channel_clip.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

enum class WrapMode { Clamp, Loop };

// Where a time falls between two frames: frame `frame`, then `alpha` in [0, 1) of the way to frame + 1.
struct FramePosition {
  int frame = 0;
  double alpha = 0.0;
};
FramePosition frame_position(double time, double frame_time, int frame_count, WrapMode wrap);

// Rotations by shortest-path slerp between frames, translations linearly.
struct SamplingJob {
  const Animation* animation = nullptr;
  double time = 0.0;
  WrapMode wrap = WrapMode::Clamp;
  Pose* output = nullptr;

  bool validate() const;
  bool run() const;
};

// Parity with the course reference: the Euler channel values are interpolated linearly (each angle unwrapped
// to the nearest turn of the previous frame's), then turned into rotations. Slower; it calls trigonometry.
struct EulerSamplingJob {
  const Skeleton* skeleton = nullptr;
  const ChannelClip* clip = nullptr;
  double time = 0.0;
  WrapMode wrap = WrapMode::Clamp;
  Pose* output = nullptr;

  bool validate() const;
  bool run() const;
};

}  // namespace marionette
