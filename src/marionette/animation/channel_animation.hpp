#pragma once
// The runtime form of a channel clip (ChannelClip, channel_clip.hpp): per frame and joint a unit quaternion
// and a translation, plus the slerp arc between consecutive frames. Built once by ChannelAnimationBuilder;
// sampling it does no trigonometry.
#include <vector>

#include <Eigen/Geometry>

#include "marionette/animation/channel_clip.hpp"
#include "marionette/animation/sampling.hpp"
#include "marionette/math/slerp.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

class ChannelAnimation {
 public:
  ChannelAnimation() = default;

  int joint_count() const { return joint_count_; }
  int frame_count() const { return frame_count_; }
  double frame_time() const { return frame_time_; }
  double duration() const { return frame_count_ > 1 ? (frame_count_ - 1) * frame_time_ : 0.0; }

  // Frame f of joint j. Consecutive frames of a joint lie in one hemisphere (dot >= 0).
  const Eigen::Quaterniond& rotation(int f, int j) const { return rotations_[index(f, j)]; }
  // Only joints with position channels have a translation track; the others keep their OFFSET.
  bool has_translation_track(int j) const { return translation_track_[j] >= 0; }
  const Eigen::Vector3d& translation(int f, int j) const {
    const int track = translation_track_[j];
    return track < 0 ? rest_translations_[j]
                     : translations_[static_cast<std::size_t>(f) * translation_track_count_ + track];
  }
  // The arc from frame f to f + 1 of joint j.
  const SlerpArc& arc(int f, int j) const { return arcs_[index(f, j)]; }

 private:
  friend struct ChannelAnimationBuilder;
  std::size_t index(int f, int j) const { return static_cast<std::size_t>(f) * joint_count_ + j; }

  int joint_count_ = 0;
  int frame_count_ = 0;
  double frame_time_ = 1.0 / 30.0;
  std::vector<Eigen::Quaterniond> rotations_;
  std::vector<int> translation_track_;  // per joint: its track, or -1
  int translation_track_count_ = 0;
  std::vector<Eigen::Vector3d> rest_translations_;
  std::vector<Eigen::Vector3d> translations_;  // frame-major, translation_track_count_ per frame
  std::vector<SlerpArc> arcs_;
};

// Builds the runtime form of `clip` on `skeleton`. Throws std::invalid_argument when the clip does not fit the
// skeleton (ChannelClip::fits).
struct ChannelAnimationBuilder {
  ChannelAnimation operator()(const Skeleton& skeleton, const ChannelClip& clip) const;
};

// Samples into a caller-owned pose: rotations by shortest-path slerp between frames, translations linearly.
// The course reference's Euler interpolation is not a mode of this job: it works on the raw values, not on
// this form, so it is channel_row_at (channel_clip.hpp), a motion row to turn into a pose like any other.
struct ChannelSamplingJob {
  const ChannelAnimation* animation = nullptr;
  double time = 0.0;
  WrapMode wrap = WrapMode::Clamp;
  Pose* output = nullptr;

  bool validate() const;
  // Returns false, writing nothing, when validate() fails.
  bool run() const;
};

}  // namespace marionette
