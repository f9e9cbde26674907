#pragma once
#include "marionette/animation/keyframe_clip.hpp"
#include "marionette/animation/sampling.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

// Samples a keyframe clip: joints without a track keep their rest transform. Rotations: STEP, shortest-path
// slerp, or the glTF cubic Hermite renormalised. Scales are written only when the clip or the rest pose has
// any.
struct KeyframeSamplingJob {
  const Skeleton* skeleton = nullptr;
  const KeyframeClip* clip = nullptr;
  double time = 0.0;
  WrapMode wrap = WrapMode::Clamp;
  Pose* output = nullptr;

  bool validate() const;
  bool run() const;
};

}  // namespace marionette
