#pragma once
// Pose keys, the editable (raw) form of keyed animation: whole poses keyed at times, with smooth motion between
// them. PoseKeysBuilder (pose_keys_animation.hpp) turns them into the runtime form that is sampled; bake.hpp
// samples them into the other clip kinds, and io/bvh.hpp writes them as BVH.
//
// A key holds every joint's local rotation and translation (a full Pose) and how to move on to the next key:
// hold (Step), straight (Linear: lerp and shortest-path slerp) or Spline, C1 through the keys. Spline
// translations are cubic Hermite curves with automatic tangents; spline rotations are cubic Bezier curves on
// the unit quaternion sphere (De Casteljau with slerps) whose control points come from the same automatic
// angular velocities, so the angular velocity is continuous through a key too. Every neighbouring key pair is
// joined along its shortest arc: a 350-degree turn keyed in steps under 180 degrees turns the way the keys go.
// Scales are not keyed: a joint keeps its rest scale.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "marionette/animation/limits.hpp"
#include "marionette/skeleton/pose.hpp"

namespace marionette {

enum class KeyInterpolation { Step, Linear, Spline };

// Keys closer than this (seconds) are at one time.
inline constexpr double kSameKeyTime = 1e-6;

std::string_view key_interpolation_name(KeyInterpolation interpolation);  // "step", "linear", "spline"
std::optional<KeyInterpolation> parse_key_interpolation(std::string_view name);

struct PoseKey {
  double time = 0.0;  // seconds
  Pose pose;          // local rotations (unit) and translations, one per joint; scales are ignored
  KeyInterpolation interpolation = KeyInterpolation::Spline;  // from this key to the next
  // Slow down into this key / start slowly out of it: the velocity there becomes zero.
  bool ease_in = false;
  bool ease_out = false;
};

// Automatic tangents (PoseKeysBuilder computes them once): where both segments at a key are splines, the
// velocity there is the derivative of the parabola through the key and its two neighbours (exact for uneven
// key spacing), limited per component as Fritsch and Carlson do so that the motion does not overshoot a key
// where it stops or turns back (for rotations, components of the angular velocity in the joint's frame);
// next to a linear segment it is that segment's velocity, so the join stays C1; next to a hold or at the ends
// of a clip that does not loop it is zero (the pose holds before the first key and after the last).
// Looping: time wraps at `length` and the last key moves on to the first key at first.time + length; a key
// at exactly first.time + length is the first key again.
struct RawPoseKeys {
  std::string name = "keys";
  double length = 0.0;  // seconds; at least the last key's time
  double fps = 30.0;    // for baking and "clip to keys"
  bool loop = false;
  std::vector<PoseKey> keys;  // by increasing time (sort_keys restores it)

  // The last key's time, or `length` when that is later.
  double duration() const;
};

// What is wrong (empty when valid): keys must have one rotation and translation per joint, finite values,
// times in [0, kMaxKeyTime] that are increasing, a length in [0, kMaxKeyTime] and fps in (0, kMaxFps].
std::string validate_pose_keys(const RawPoseKeys& clip, int joint_count);

// Whether two sets of keys play the same motion (same times, poses, interpolations, eases, length and
// looping): a runtime form built from one plays the other.
bool same_motion(const RawPoseKeys& a, const RawPoseKeys& b);

// Sorts the keys by time (stable, so keys at one time keep their order).
void sort_keys(RawPoseKeys& clip);
// Adds `key` at its time, replacing a key already within 1e-6 s of it; returns its index.
int set_key(RawPoseKeys& clip, PoseKey key);
// Moves key `index` to `time` (clamped to [0, kMaxKeyTime]), keeping the keys in order; returns its new index
// (-1 for no key).
int move_key(RawPoseKeys& clip, int index, double time);

}  // namespace marionette
