#include "marionette/animation/clip.hpp"

#include "marionette/animation/keyframe_sampling.hpp"

namespace marionette {

const std::string& Clip::name() const {
  return std::visit([](const auto& m) -> const std::string& { return m.name; }, motion);
}

double Clip::duration() const {
  if (const ChannelClip* c = channels()) return c->duration();
  return keyframes()->duration;
}

ClipPlayer::ClipPlayer(const Skeleton& skeleton, const Clip& clip) : skeleton_(&skeleton), clip_(&clip) {
  if (const ChannelClip* c = clip.channels(); c != nullptr && c->frame_count > 0) animation_.emplace(skeleton, *c);
}

bool ClipPlayer::sample(double time, WrapMode wrap, Pose& out) const {
  if (animation_) return SamplingJob{&*animation_, time, wrap, &out}.run();
  if (const KeyframeClip* k = clip_->keyframes()) return KeyframeSamplingJob{skeleton_, k, time, wrap, &out}.run();
  // A channel clip without frames: the rest pose.
  if (out.joint_count() != skeleton_->joint_count()) return false;
  out = rest_pose(*skeleton_);
  return true;
}

}  // namespace marionette
