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
  rotations_.resize(n);
  translations_.resize(n);
  arcs_.resize(n);
  Pose pose(joint_count_);
  for (int f = 0; f < frame_count_; ++f) {
    pose_from_channels(skeleton, clip.frame(f), pose);
    for (int j = 0; j < joint_count_; ++j) {
      Eigen::Quaterniond q = pose.rotations[j].normalized();
      if (f > 0 && q.dot(rotations_[index(f - 1, j)]) < 0.0) q.coeffs() = -q.coeffs();
      rotations_[index(f, j)] = q;
      translations_[index(f, j)] = pose.translations[j];
      if (f > 0) arcs_[index(f - 1, j)] = slerp_arc(rotations_[index(f - 1, j)], q);
    }
  }
}

}  // namespace marionette
