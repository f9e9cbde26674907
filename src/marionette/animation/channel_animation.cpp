#include "marionette/animation/channel_animation.hpp"

#include <stdexcept>

namespace marionette {

ChannelAnimation ChannelAnimationBuilder::operator()(const Skeleton& skeleton, const ChannelClip& clip) const {
  if (!clip.fits(skeleton))
    throw std::invalid_argument("ChannelAnimationBuilder: the clip's channels do not match the skeleton");
  ChannelAnimation out;
  out.joint_count_ = skeleton.joint_count();
  out.frame_count_ = clip.frame_count;
  out.frame_time_ = clip.frame_time;
  const int n = out.joint_count_;
  out.translation_track_.assign(n, -1);
  for (int j = 0; j < n; ++j) {
    out.rest_translations_.push_back(skeleton.joint(j).offset);
    for (Channel c : clip.layout.channels(j))
      if (!is_rotation(c)) out.translation_track_[j] = out.translation_track_count_;
    if (out.translation_track_[j] >= 0) ++out.translation_track_count_;
  }
  const std::size_t samples = static_cast<std::size_t>(out.frame_count_) * n;
  out.rotations_.resize(samples);
  out.translations_.resize(static_cast<std::size_t>(out.frame_count_) * out.translation_track_count_);
  out.arcs_.resize(samples);
  Pose pose(n);
  for (int f = 0; f < out.frame_count_; ++f) {
    pose_from_channels(skeleton, clip.layout, clip.frame(f), pose);
    for (int j = 0; j < n; ++j) {
      Eigen::Quaterniond q = pose.rotations[j].normalized();
      if (f > 0 && q.dot(out.rotations_[out.index(f - 1, j)]) < 0.0) q.coeffs() = -q.coeffs();
      out.rotations_[out.index(f, j)] = q;
      if (out.translation_track_[j] >= 0)
        out.translations_[static_cast<std::size_t>(f) * out.translation_track_count_ + out.translation_track_[j]] =
            pose.translations[j];
      if (f > 0) out.arcs_[out.index(f - 1, j)] = slerp_arc(out.rotations_[out.index(f - 1, j)], q);
    }
  }
  return out;
}

bool ChannelSamplingJob::validate() const {
  return animation != nullptr && output != nullptr && animation->frame_count() > 0 &&
         output->joint_count() == animation->joint_count() && output->translations.size() == output->rotations.size();
}

bool ChannelSamplingJob::run() const {
  if (!validate()) return false;
  const ChannelAnimation& a = *animation;
  const FramePosition at = frame_position(time, a.frame_time(), a.frame_count(), wrap);
  const int n = a.joint_count();
  output->scales.clear();
  if (at.alpha == 0.0) {
    for (int j = 0; j < n; ++j) {
      output->rotations[j] = a.rotation(at.frame, j);
      output->translations[j] = a.translation(at.frame, j);
    }
    return true;
  }
  const double t = at.alpha;
  for (int j = 0; j < n; ++j) {
    output->rotations[j] = slerp(a.rotation(at.frame, j), a.rotation(at.frame + 1, j), a.arc(at.frame, j), t);
    output->translations[j] =
        a.has_translation_track(j)
            ? Eigen::Vector3d((1.0 - t) * a.translation(at.frame, j) + t * a.translation(at.frame + 1, j))
            : a.translation(at.frame, j);
  }
  return true;
}

}  // namespace marionette
