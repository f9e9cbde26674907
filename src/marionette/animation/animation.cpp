#include "marionette/animation/animation.hpp"

#include <stdexcept>

#include "marionette/skeleton/pose.hpp"

namespace marionette {

Animation::Animation(const Skeleton& skeleton, const ChannelClip& clip)
    : joint_count_(skeleton.joint_count()), frame_count_(clip.frame_count), frame_time_(clip.frame_time) {
  if (clip.channel_count != skeleton.channel_count() ||
      clip.values.size() != static_cast<std::size_t>(clip.frame_count) * clip.channel_count)
    throw std::invalid_argument("Animation: the clip's channels do not match the skeleton");
  const std::size_t n = static_cast<std::size_t>(frame_count_) * joint_count_;
  translation_track_.assign(joint_count_, -1);
  for (int j = 0; j < joint_count_; ++j) {
    rest_translations_.push_back(skeleton.joint(j).offset);
    for (Channel c : skeleton.joint(j).channels)
      if (!is_rotation(c)) translation_track_[j] = translation_track_count_;
    if (translation_track_[j] >= 0) ++translation_track_count_;
  }
  rotations_.resize(n);
  translations_.resize(static_cast<std::size_t>(frame_count_) * translation_track_count_);
  arcs_.resize(n);
  Pose pose(joint_count_);
  for (int f = 0; f < frame_count_; ++f) {
    pose_from_channels(skeleton, clip.frame(f), pose);
    for (int j = 0; j < joint_count_; ++j) {
      Eigen::Quaterniond q = pose.rotations[j].normalized();
      if (f > 0 && q.dot(rotations_[index(f - 1, j)]) < 0.0) q.coeffs() = -q.coeffs();
      rotations_[index(f, j)] = q;
      if (translation_track_[j] >= 0)
        translations_[static_cast<std::size_t>(f) * translation_track_count_ + translation_track_[j]] =
            pose.translations[j];
      if (f > 0) arcs_[index(f - 1, j)] = slerp_arc(rotations_[index(f - 1, j)], q);
    }
  }
}

}  // namespace marionette
