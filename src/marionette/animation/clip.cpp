#include "marionette/animation/clip.hpp"

namespace marionette {

const std::string& Clip::name() const {
  return std::visit([](const auto& m) -> const std::string& { return m.name; }, motion);
}

double Clip::duration() const {
  if (const ChannelClip* c = channels()) return c->duration();
  return tracks()->duration;
}

ClipPlayer::ClipPlayer(const Skeleton& skeleton, const Clip& clip) : skeleton_(&skeleton), duration_(clip.duration()) {
  if (const ChannelClip* c = clip.channels(); c != nullptr && c->frame_count > 0)
    animation_ = ChannelAnimationBuilder{}(skeleton, *c);
  else if (const RawTrackClip* t = clip.tracks())
    animation_ = TrackAnimationBuilder{}(skeleton, *t);
}

bool ClipPlayer::sample(double time, WrapMode wrap, Pose& out) const {
  if (const ChannelAnimation* a = std::get_if<ChannelAnimation>(&animation_))
    return ChannelSamplingJob{a, time, wrap, &out}.run();
  if (const TrackAnimation* a = std::get_if<TrackAnimation>(&animation_))
    return TrackSamplingJob{a, time, wrap, &out}.run();
  // A channel clip without frames: the rest pose.
  if (out.joint_count() != skeleton_->joint_count()) return false;
  out = rest_pose(*skeleton_);
  return true;
}

}  // namespace marionette
