#pragma once
// A clip of either kind, and one way to play it.
#include <string>
#include <variant>

#include "marionette/animation/channel_animation.hpp"
#include "marionette/animation/channel_clip.hpp"
#include "marionette/animation/raw_track_clip.hpp"
#include "marionette/animation/sampling.hpp"
#include "marionette/animation/track_animation.hpp"

namespace marionette {

struct Clip {
  // BVH motion (Euler channel values per frame) or keyframe tracks (glTF, FBX, COLLADA).
  std::variant<ChannelClip, RawTrackClip> motion;

  const std::string& name() const;
  double duration() const;
  const ChannelClip* channels() const { return std::get_if<ChannelClip>(&motion); }
  const RawTrackClip* tracks() const { return std::get_if<RawTrackClip>(&motion); }
};

// Plays a clip on its skeleton through the clip's runtime form, built once here (ChannelAnimation for channel
// clips, TrackAnimation for tracks). The skeleton must outlive the player. Throws std::invalid_argument when
// the clip does not fit the skeleton.
class ClipPlayer {
 public:
  ClipPlayer(const Skeleton& skeleton, const Clip& clip);
  double duration() const { return duration_; }
  // Returns false when `out` does not match the skeleton.
  bool sample(double time, WrapMode wrap, Pose& out) const;

 private:
  const Skeleton* skeleton_;
  double duration_;
  // None for a channel clip without frames, which plays the rest pose.
  std::variant<std::monostate, ChannelAnimation, TrackAnimation> animation_;
};

}  // namespace marionette
