#pragma once
// The runtime form of pose keys (RawPoseKeys, keys.hpp): built once, it holds per segment between two keys
// and per joint the curve's coefficients, the automatic tangents (Fritsch-Carlson limited) and the quaternion
// Bezier control points computed once at build time, so that sampling only evaluates the curves.
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "marionette/animation/keys.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

class PoseKeysAnimation {
 public:
  // A great-circle arc between two control points of a Bezier rotation: its angle and sine, computed once.
  struct Arc {
    double angle = 0.0;
    double sin = 0.0;
  };
  // One joint over one segment. Step holds rotations[0] and translations[0]; Linear goes from index 0 to
  // index 1 (rotations: shortest-path slerp from rotations[0] to rotations[3]); Spline is the cubic Bezier
  // a = rotations[0], c1, c2, b = rotations[3] (b in a's hemisphere) and the cubic Hermite through
  // translations[0], translations[1] with velocities[0], velocities[1] (per second).
  struct JointCurve {
    Eigen::Quaterniond rotations[4];
    Arc arcs[3];  // a to c1, c1 to c2, c2 to b
    Eigen::Vector3d translations[2];
    Eigen::Vector3d velocities[2];
  };
  struct Segment {
    double start = 0.0;  // seconds
    double span = 0.0;   // seconds to the next key; 0 for the last key of a clip that does not loop
    KeyInterpolation interpolation = KeyInterpolation::Step;
    bool ease_start = false, ease_end = false;
  };

  PoseKeysAnimation() = default;

  int joint_count() const { return static_cast<int>(rest_.rotations.size()); }
  bool empty() const { return segments_.empty(); }
  bool looping() const { return looping_; }
  // Seconds a looping clip repeats after; its segments start at start_time().
  double cycle() const { return cycle_; }
  double start_time() const { return segments_.empty() ? 0.0 : segments_.front().start; }
  int segment_count() const { return static_cast<int>(segments_.size()); }
  std::span<const Segment> segments() const { return segments_; }
  const Segment& segment(int s) const { return segments_[s]; }
  const JointCurve& curve(int s, int j) const { return curves_[static_cast<std::size_t>(s) * joint_count() + j]; }
  // The skeleton's rest pose (with its rest scales, when any is not one): what a clip without keys plays.
  const Pose& rest() const { return rest_; }

 private:
  friend struct PoseKeysBuilder;
  bool looping_ = false;
  double cycle_ = 0.0;
  std::vector<Segment> segments_;   // one per key of the cycle, by time
  std::vector<JointCurve> curves_;  // segment-major, joint_count() per segment
  Pose rest_;
};

// Builds the runtime form of `keys` on `skeleton` (see RawPoseKeys for the curves). Throws
// std::invalid_argument when a key's pose does not have one rotation and translation per joint or the keys
// are not in time order (what sampling could not read).
struct PoseKeysBuilder {
  PoseKeysAnimation operator()(const Skeleton& skeleton, const RawPoseKeys& keys) const;
};

// Which side of a key time a sample is taken on: where the velocity jumps (a hold, a linear segment, an ease)
// the two sides have different velocities.
enum class SampleSide { After, Before };

// Samples the keys into a caller-owned pose; without keys, the rest pose. With `velocity` set, it also gets
// each joint's analytic time derivative there (one-sided, by `side`): rotations as the derivative of the
// quaternion's coefficients (x, y, z, w, as glTF's cubic tangents), translations per second; zero where the
// pose holds.
struct PoseKeysSamplingJob {
  struct Velocity {
    std::vector<Eigen::Vector4d> rotations;
    std::vector<Eigen::Vector3d> translations;
  };

  const PoseKeysAnimation* animation = nullptr;
  double time = 0.0;  // wraps when the keys loop, else clamps to the first and last key
  Pose* output = nullptr;
  Velocity* velocity = nullptr;  // optional, resized to the joint count
  SampleSide side = SampleSide::After;

  bool validate() const;
  // Returns false, writing nothing, when validate() fails.
  bool run() const;
};

}  // namespace marionette
