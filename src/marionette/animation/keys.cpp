#include "marionette/animation/keys.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace marionette {

std::string_view key_interpolation_name(KeyInterpolation interpolation) {
  switch (interpolation) {
    case KeyInterpolation::Step: return "step";
    case KeyInterpolation::Linear: return "linear";
    case KeyInterpolation::Spline: break;
  }
  return "spline";
}

std::optional<KeyInterpolation> parse_key_interpolation(std::string_view name) {
  for (KeyInterpolation i : {KeyInterpolation::Step, KeyInterpolation::Linear, KeyInterpolation::Spline})
    if (key_interpolation_name(i) == name) return i;
  return std::nullopt;
}

double RawPoseKeys::duration() const { return keys.empty() ? length : std::max(length, keys.back().time); }

std::string validate_pose_keys(const RawPoseKeys& clip, int joint_count) {
  if (!(clip.length >= 0.0 && clip.length <= kMaxKeyTime))
    return fmt::format("length {} is not a number of seconds in [0, {}]", clip.length, kMaxKeyTime);
  if (!std::isfinite(clip.fps) || clip.fps <= 0.0 || clip.fps > kMaxFps)
    return fmt::format("fps {} is not a finite rate in (0, {}]", clip.fps, kMaxFps);
  for (std::size_t k = 0; k < clip.keys.size(); ++k) {
    const PoseKey& key = clip.keys[k];
    if (!(key.time >= 0.0 && key.time <= kMaxKeyTime))
      return fmt::format("key {}: time {} is not a number of seconds in [0, {}]", k, key.time, kMaxKeyTime);
    if (k > 0 && key.time < clip.keys[k - 1].time)
      return fmt::format("key {}: time {} is before the previous key's {}", k, key.time, clip.keys[k - 1].time);
    if (key.pose.joint_count() != joint_count || static_cast<int>(key.pose.translations.size()) != joint_count)
      return fmt::format("key {}: a pose of {} joints, the skeleton has {}", k, key.pose.joint_count(), joint_count);
    for (int j = 0; j < joint_count; ++j) {
      const Eigen::Quaterniond& q = key.pose.rotations[j];
      if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-6)
        return fmt::format("key {}: joint {}: the rotation is not a unit quaternion", k, j);
      if (!key.pose.translations[j].allFinite())
        return fmt::format("key {}: joint {}: the translation is not finite", k, j);
    }
  }
  return {};
}

bool same_motion(const RawPoseKeys& a, const RawPoseKeys& b) {
  const auto same_pose = [](const Pose& p, const Pose& q) {
    if (p.joint_count() != q.joint_count() || p.translations.size() != q.translations.size()) return false;
    for (int j = 0; j < p.joint_count(); ++j)
      if (p.rotations[j].coeffs() != q.rotations[j].coeffs() || p.translations[j] != q.translations[j]) return false;
    return true;
  };
  const auto same_key = [&](const PoseKey& k, const PoseKey& l) {
    return k.time == l.time && k.interpolation == l.interpolation && k.ease_in == l.ease_in &&
           k.ease_out == l.ease_out && same_pose(k.pose, l.pose);
  };
  return a.length == b.length && a.loop == b.loop &&
         std::equal(a.keys.begin(), a.keys.end(), b.keys.begin(), b.keys.end(), same_key);
}

void sort_keys(RawPoseKeys& clip) {
  std::stable_sort(clip.keys.begin(), clip.keys.end(),
                   [](const PoseKey& a, const PoseKey& b) { return a.time < b.time; });
}

int set_key(RawPoseKeys& clip, PoseKey key) {
  for (std::size_t k = 0; k < clip.keys.size(); ++k)
    if (std::abs(clip.keys[k].time - key.time) < kSameKeyTime) {
      clip.keys[k] = std::move(key);
      return static_cast<int>(k);
    }
  const auto it = std::upper_bound(clip.keys.begin(), clip.keys.end(), key.time,
                                   [](double t, const PoseKey& k) { return t < k.time; });
  // The new key's iterator first: begin() taken before the insert would be stale after a reallocation.
  const auto inserted = clip.keys.insert(it, std::move(key));
  return static_cast<int>(inserted - clip.keys.begin());
}

int move_key(RawPoseKeys& clip, int index, double time) {
  if (index < 0 || index >= static_cast<int>(clip.keys.size())) return -1;
  PoseKey key = std::move(clip.keys[static_cast<std::size_t>(index)]);
  clip.keys.erase(clip.keys.begin() + index);
  key.time = std::isfinite(time) ? std::clamp(time, 0.0, kMaxKeyTime) : 0.0;
  // After any keys at that time already, so that moving a key onto another never swaps their order.
  const auto it = std::upper_bound(clip.keys.begin(), clip.keys.end(), key.time,
                                   [](double t, const PoseKey& k) { return t < k.time; });
  const auto inserted = clip.keys.insert(it, std::move(key));
  return static_cast<int>(inserted - clip.keys.begin());
}

}  // namespace marionette
