#pragma once
// A clip of either kind, and one way to play it.
#include <optional>
#include <string>
#include <variant>

#include "marionette/animation/animation.hpp"
#include "marionette/animation/channel_clip.hpp"
#include "marionette/animation/keyframe_clip.hpp"
#include "marionette/animation/sampling.hpp"

namespace marionette {

struct Clip {
  // BVH motion (Euler channel values per frame) or keyframe tracks (glTF, FBX, COLLADA).
  std::variant<ChannelClip, KeyframeClip> motion;

  const std::string& name() const;
  double duration() const;
  const ChannelClip* channels() const { return std::get_if<ChannelClip>(&motion); }
  const KeyframeClip* keyframes() const { return std::get_if<KeyframeClip>(&motion); }
};

// Plays a clip on its skeleton: channel clips through the precomputed Animation, keyframe clips directly.
// Both must outlive the player.
class ClipPlayer {
 public:
  ClipPlayer(const Skeleton& skeleton, const Clip& clip);
  double duration() const { return clip_->duration(); }
  // Returns false when `out` does not match the skeleton.
  bool sample(double time, WrapMode wrap, Pose& out) const;

 private:
  const Skeleton* skeleton_;
  const Clip* clip_;
  std::optional<Animation> animation_;
};

}  // namespace marionette
