#include "marionette/animation/raw_track_clip.hpp"

#include <cmath>

#include <fmt/format.h>

namespace marionette {
namespace {

bool all_finite(const Eigen::Vector3d& v) { return v.allFinite(); }
bool all_finite(const Eigen::Quaterniond& q) { return q.coeffs().allFinite(); }

template <class V>
std::string check_track(const RawTrack<V>& track, int joint, const char* what) {
  if (track.empty()) return {};
  const std::size_t per_key = track.interpolation == TrackInterpolation::CubicSpline ? 3 : 1;
  if (track.values.size() != per_key * track.times.size())
    return fmt::format("joint {} {} track: {} values for {} keys", joint, what, track.values.size(),
                       track.times.size());
  for (std::size_t k = 0; k < track.times.size(); ++k)
    if (!std::isfinite(track.times[k]) || (k > 0 && track.times[k] < track.times[k - 1]))
      return fmt::format("joint {} {} track: key {} time {} is not finite and increasing", joint, what, k,
                         track.times[k]);
  for (const V& v : track.values)
    if (!all_finite(v)) return fmt::format("joint {} {} track: a value is not finite", joint, what);
  return {};
}

}  // namespace

std::string validate_track_clip(const RawTrackClip& clip, int joint_count) {
  if (static_cast<int>(clip.joints.size()) != joint_count)
    return fmt::format("clip \"{}\" has tracks for {} joints, the skeleton {}", clip.name, clip.joints.size(),
                       joint_count);
  for (int j = 0; j < joint_count; ++j) {
    const RawJointTracks& t = clip.joints[j];
    for (const std::string& problem : {check_track(t.translation, j, "translation"),
                                       check_track(t.rotation, j, "rotation"), check_track(t.scale, j, "scale")})
      if (!problem.empty()) return fmt::format("clip \"{}\": {}", clip.name, problem);
  }
  return {};
}

}  // namespace marionette
