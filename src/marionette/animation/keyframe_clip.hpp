#pragma once
// Motion as keyframes with their own times per joint and property, as glTF, FBX and COLLADA store it:
// translation, rotation and scale tracks, each STEP, LINEAR or CUBICSPLINE (glTF's Hermite form).
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace marionette {

enum class Interpolation { Step, Linear, CubicSpline };

template <class Value>
struct Track {
  Interpolation interpolation = Interpolation::Linear;
  std::vector<double> times;  // seconds, increasing
  // One value per key; for CubicSpline three per key: in-tangent, value, out-tangent (glTF's layout).
  std::vector<Value> values;

  bool empty() const { return times.empty(); }
};

// Tracks of one joint; an empty track leaves the joint's rest value.
struct JointTracks {
  Track<Eigen::Vector3d> translation;
  Track<Eigen::Quaterniond> rotation;
  Track<Eigen::Vector3d> scale;
};

struct KeyframeClip {
  std::string name;
  double duration = 0.0;            // the last key time of any track
  std::vector<JointTracks> joints;  // one per skeleton joint
};

// Checks the tracks' shapes (times finite and increasing, value counts matching the interpolation, values
// finite). Returns an empty string when valid, else what is wrong.
std::string validate_keyframe_clip(const KeyframeClip& clip, int joint_count);

}  // namespace marionette
