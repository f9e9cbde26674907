#pragma once
// Motion as keyframe tracks with their own times per joint and property, as glTF, FBX and COLLADA store it:
// translation, rotation and scale tracks, each STEP, LINEAR or CUBICSPLINE (glTF's Hermite form). This is
// the editable (raw) form, as files read and write it; TrackAnimationBuilder (track_animation.hpp) turns it
// into the runtime form that is sampled.
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace marionette {

// Named apart from pose keys' KeyInterpolation (keys.hpp): these are glTF's three sampler interpolations.
enum class TrackInterpolation { Step, Linear, CubicSpline };

template <class Value>
struct RawTrack {
  TrackInterpolation interpolation = TrackInterpolation::Linear;
  std::vector<double> times;  // seconds, increasing
  // One value per key; for CubicSpline three per key: in-tangent, value, out-tangent (glTF's layout).
  std::vector<Value> values;

  bool empty() const { return times.empty(); }
};

// Tracks of one joint; an empty track leaves the joint's rest value.
struct RawJointTracks {
  RawTrack<Eigen::Vector3d> translation;
  RawTrack<Eigen::Quaterniond> rotation;
  RawTrack<Eigen::Vector3d> scale;
};

struct RawTrackClip {
  std::string name;
  double duration = 0.0;               // the last key time of any track
  std::vector<RawJointTracks> joints;  // one per skeleton joint
};

// Checks the tracks' shapes (times finite and increasing, value counts matching the interpolation, values
// finite). Returns an empty string when valid, else what is wrong.
std::string validate_track_clip(const RawTrackClip& clip, int joint_count);

}  // namespace marionette
