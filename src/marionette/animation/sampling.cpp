#include "marionette/animation/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace marionette {

FramePosition frame_position(double time, double frame_time, int frame_count, WrapMode wrap) {
  if (frame_count <= 1 || !(frame_time > 0.0) || !std::isfinite(time)) return {};
  const double duration = (frame_count - 1) * frame_time;
  double t = time;
  if (wrap == WrapMode::Loop) {
    t = std::fmod(t, duration);
    if (t < 0.0) t += duration;
  }
  t = std::clamp(t, 0.0, duration);
  const double x = t / frame_time;
  const int last_segment = frame_count - 2;
  const int frame = std::min(static_cast<int>(x), last_segment);
  const double alpha = std::clamp(x - frame, 0.0, 1.0);
  if (alpha >= 1.0) return {frame + 1, 0.0};
  return {frame, alpha};
}

bool SamplingJob::validate() const {
  return animation != nullptr && output != nullptr && animation->frame_count() > 0 &&
         output->joint_count() == animation->joint_count() &&
         output->translations.size() == output->rotations.size();
}

bool SamplingJob::run() const {
  if (!validate()) return false;
  const Animation& a = *animation;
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
    output->translations[j] = a.has_translation_track(j)
                                  ? Eigen::Vector3d((1.0 - t) * a.translation(at.frame, j) + t * a.translation(at.frame + 1, j))
                                  : a.translation(at.frame, j);
  }
  return true;
}

bool EulerSamplingJob::validate() const {
  return skeleton != nullptr && clip != nullptr && output != nullptr && clip->frame_count > 0 &&
         clip->channel_count == skeleton->channel_count() && output->joint_count() == skeleton->joint_count() &&
         clip->values.size() == static_cast<std::size_t>(clip->frame_count) * clip->channel_count;
}

bool EulerSamplingJob::run() const {
  if (!validate()) return false;
  const FramePosition at = frame_position(time, clip->frame_time, clip->frame_count, wrap);
  const auto a = clip->frame(at.frame);
  std::vector<double> row(a.begin(), a.end());
  if (at.alpha > 0.0) {
    const auto b = clip->frame(at.frame + 1);
    for (int i = 0; i < skeleton->joint_count(); ++i) {
      const Joint& joint = skeleton->joint(i);
      const int first = skeleton->channel_offset(i);
      for (std::size_t c = 0; c < joint.channels.size(); ++c) {
        const std::size_t k = first + c;
        const double target = is_rotation(joint.channels[c]) ? unwrap_angle(b[k], a[k], 360.0) : b[k];
        row[k] = (1.0 - at.alpha) * a[k] + at.alpha * target;
      }
    }
  }
  pose_from_channels(*skeleton, row, *output);
  output->scales.clear();
  return true;
}

}  // namespace marionette
