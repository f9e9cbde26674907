#pragma once
// Keyed animation: whole poses keyed at times, with smooth motion between them.
//
// A key holds every joint's local rotation and translation (a full Pose) and how to move on to the next key:
// hold (Step), straight (Linear: lerp and shortest-path slerp) or Spline, C1 through the keys. Spline
// translations are cubic Hermite curves with automatic tangents; spline rotations are cubic Bezier curves on
// the unit quaternion sphere (De Casteljau with slerps) whose control points come from the same automatic
// angular velocities, so the angular velocity is continuous through a key too. Every neighbouring key pair is
// joined along its shortest arc: a 350-degree turn keyed in steps under 180 degrees turns the way the keys go.
// Scales are not keyed: a joint keeps its rest scale.
#include <span>
#include <string>
#include <string_view>
#include <optional>
#include <vector>

#include "marionette/animation/limits.hpp"
#include "marionette/animation/channel_clip.hpp"
#include "marionette/animation/clip.hpp"
#include "marionette/animation/keyframe_clip.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

enum class KeyInterpolation { Step, Linear, Spline };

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

// Automatic tangents: where both segments at a key are splines, the velocity there is the derivative of the
// parabola through the key and its two neighbours (exact for uneven key spacing), limited per component as
// Fritsch and Carlson do so that the motion does not overshoot a key where it stops or turns back (for
// rotations, components of the angular velocity in the joint's frame); next to a linear segment
// it is that segment's velocity, so the join stays C1; next to a hold or at the ends of a clip that does not
// loop it is zero (the pose holds before the first key and after the last).
// Looping: time wraps at `length` and the last key moves on to the first key at first.time + length; a key
// at exactly first.time + length is the first key again.
struct KeyedClip {
  std::string name = "keys";
  double length = 0.0;  // seconds; at least the last key's time
  double fps = 30.0;    // for baking and "clip to keys"
  bool loop = false;
  std::vector<PoseKey> keys;  // by increasing time (sort_keys restores it)

  // The last key's time, or `length` when that is later.
  double duration() const;
};

// What is wrong (empty when valid): keys must have one rotation and translation per joint, finite values,
// times in [0, kMaxKeyTime] that are increasing, a length in [0, kMaxKeyTime] and fps in (0, 10000].
std::string validate_keyed_clip(const KeyedClip& clip, int joint_count);

// Sorts the keys by time (stable, so keys at one time keep their order).
void sort_keys(KeyedClip& clip);
// Adds `key` at its time, replacing a key already within 1e-6 s of it; returns its index.
int set_key(KeyedClip& clip, PoseKey key);
// Moves key `index` to `time` (clamped to [0, kMaxKeyTime]), keeping the keys in order; returns its new index
// (-1 for no key).
int move_key(KeyedClip& clip, int index, double time);

// Samples the keys into a caller-owned pose; without keys, the rest pose. The keys must be in time order
// (validate_keyed_clip checks that once; keys out of order give a wrong pose, never a read out of bounds).
struct KeyedSamplingJob {
  const Skeleton* skeleton = nullptr;
  const KeyedClip* clip = nullptr;
  double time = 0.0;  // wraps when clip->loop, else clamps to the first and last key
  Pose* output = nullptr;

  // The pointers and the output's size: constant time in the keys.
  bool validate() const;
  // Returns false, writing nothing, when validate() fails or a key it reads has a pose of the wrong size.
  bool run() const;
};

// The motion-row values (degrees and file units) for `pose` on `skeleton`'s channels, each Euler angle
// triple in the joint's own channel order and, given the previous row, the solution and turn nearest to it,
// so that a sampled turn stays continuous. Joints whose rotation channels form no Euler order get the
// angles of their nearest rotation about the axes they have (exact when the pose only uses those axes).
std::vector<double> channels_from_pose(const Skeleton& skeleton, const Pose& pose,
                                       std::span<const double> previous_row = {});

// The skeleton to write the keys to as BVH: each joint keeps its channels when its rotation channels form an
// Euler order, else gets rotations in its editing_order (X, Y, Z); a joint whose translation the keys move (every root)
// gets Xposition Yposition Zposition in front unless it has all three. Rest rotations are folded into the
// channels (BVH has none) and rest scales are dropped.
Skeleton bvh_export_skeleton(const Skeleton& skeleton, const KeyedClip& clip);

// Sampled every 1/fps seconds from 0 to the last whole frame at or before duration() (BVH frames are evenly
// spaced), on
// `export_skeleton`'s channels (see bvh_export_skeleton), angles continuous from frame to frame. Throws
// std::invalid_argument for more than kMaxBakedSamples frames or kMaxBakedJointSamples frames times joints, or an
// fps that is not positive.
ChannelClip keys_to_channel_clip(const Skeleton& skeleton, const KeyedClip& clip, const Skeleton& export_skeleton,
                                 double fps);

// Sampled every 1/fps seconds as glTF tracks: Linear (values) or CubicSpline (values with their one-sided
// time derivatives as in- and out-tangents, so the curve's velocity survives). Every joint gets a rotation
// and translation track; duration() is the clip's. Throws as keys_to_channel_clip does.
KeyframeClip keys_to_keyframe_clip(const Skeleton& skeleton, const KeyedClip& clip, double fps,
                                   Interpolation interpolation);

// A clip turned into spline keys every 1/fps seconds (and one at its end), length and loop taken from it.
// Throws as keys_to_channel_clip does.
KeyedClip keys_from_clip(const Skeleton& skeleton, const Clip& clip, double fps, bool loop);

}  // namespace marionette
