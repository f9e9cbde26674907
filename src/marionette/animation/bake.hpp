#pragma once
// Pose keys sampled into the other clip kinds (BVH channels are written by io/bvh.hpp), and clips turned into
// keys.
#include "marionette/animation/clip.hpp"
#include "marionette/animation/raw_track_clip.hpp"
#include "marionette/animation/keys.hpp"
#include "marionette/animation/limits.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

// Samples at 0, 1/fps, ... up to the last whole frame at or before `duration`. Throws std::invalid_argument
// for more than kMaxBakedSamples frames or an fps that is not positive.
int baked_frame_count(double duration, double fps);

// Sampled every 1/fps seconds as glTF tracks: Linear (values) or CubicSpline (values with the curve's
// one-sided time derivatives, taken from the curve itself, as in- and out-tangents, so the curve's velocity
// survives). Every joint gets a rotation and translation track; duration() is the clip's. Throws as
// baked_frame_count does, and std::invalid_argument for keys that do not fit the skeleton.
RawTrackClip keys_to_track_clip(const Skeleton& skeleton, const RawPoseKeys& keys, double fps,
                                TrackInterpolation interpolation);

// A clip turned into spline keys every 1/fps seconds (and one at its end), length and loop taken from it.
// Throws as baked_frame_count does.
RawPoseKeys keys_from_clip(const Skeleton& skeleton, const Clip& clip, double fps, bool loop);

}  // namespace marionette
