#pragma once
// The runtime form of keyframe tracks (RawTrackClip, raw_track_clip.hpp), built once: tracks keyed at the
// same times share one timeline, so that sampling finds the key segment once per timeline (by division where
// the keys are evenly spaced, else by binary search); LINEAR rotation keys lie in one hemisphere along their
// track with each segment's slerp arc precomputed, so that sampling calls no trigonometric function; the
// rest pose fills the joints without tracks.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "marionette/animation/raw_track_clip.hpp"
#include "marionette/animation/sampling.hpp"
#include "marionette/math/slerp.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

class TrackAnimation {
 public:
  TrackAnimation() = default;

  int joint_count() const { return rest_.joint_count(); }
  double duration() const { return duration_; }
  // Distinct key times among the tracks, and the tracks.
  int timeline_count() const { return static_cast<int>(timelines_.size()); }
  int track_count() const { return static_cast<int>(tracks_.size()); }
  // The skeleton's rest pose, with scales when the clip or the rest pose has any.
  const Pose& rest() const { return rest_; }

 private:
  friend struct TrackAnimationBuilder;
  friend struct TrackSamplingJob;

  enum class Target : std::uint8_t { Translation, Rotation, Scale };
  struct Timeline {
    std::size_t first_time = 0;  // into times_
    std::size_t key_count = 0;
    // The key spacing where every key lies within half of it of the even grid (the segment is then found by
    // division and a step or two), else 0 (binary search).
    double step = 0.0;
    std::size_t first_track = 0, track_count = 0;  // into tracks_
  };
  struct Track {
    int joint = 0;
    Target target = Target::Translation;
    TrackInterpolation interpolation = TrackInterpolation::Linear;
    std::size_t first_value = 0;  // into vectors_ (translation, scale) or rotations_
    std::size_t first_arc = 0;    // into arcs_, LINEAR rotations only
  };

  double duration_ = 0.0;
  std::vector<double> times_;
  std::vector<Timeline> timelines_;
  std::vector<Track> tracks_;  // by timeline
  std::vector<Eigen::Vector3d> vectors_;
  std::vector<Eigen::Quaterniond> rotations_;
  std::vector<SlerpArc> arcs_;  // per LINEAR rotation segment: from key k to k + 1
  Pose rest_;
};

// Builds the runtime form of `clip` on `skeleton`. Throws std::invalid_argument when the clip does not fit
// it (validate_track_clip).
struct TrackAnimationBuilder {
  TrackAnimation operator()(const Skeleton& skeleton, const RawTrackClip& clip) const;
};

// Samples the tracks into a caller-owned pose: joints without a track keep their rest transform. Rotations:
// STEP, shortest-path slerp, or the glTF cubic Hermite of the coefficients renormalised. Scales are written
// only when the clip or the rest pose has any. A LINEAR rotation may come out as the negated quaternion of
// the raw keys' slerp (the same rotation), since its keys were put in one hemisphere.
struct TrackSamplingJob {
  const TrackAnimation* animation = nullptr;
  double time = 0.0;
  WrapMode wrap = WrapMode::Clamp;  // Loop wraps at the clip's duration
  Pose* output = nullptr;

  bool validate() const;
  // Returns false, writing nothing, when validate() fails.
  bool run() const;
};

}  // namespace marionette
