#include "marionette/animation/keyframe_sampling.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "marionette/math/slerp.hpp"

namespace marionette {
namespace {

// The key segment holding `time`: keys k and k + 1, u in [0, 1] between them (k + 1 == k at the ends).
struct Segment {
  std::size_t k = 0;
  std::size_t next = 0;
  double u = 0.0;
  double span = 0.0;  // seconds between the two keys
};

Segment find_segment(const std::vector<double>& times, double time) {
  if (time <= times.front()) return {0, 0, 0.0, 0.0};
  if (time >= times.back()) return {times.size() - 1, times.size() - 1, 0.0, 0.0};
  const auto it = std::upper_bound(times.begin(), times.end(), time);
  const auto next = static_cast<std::size_t>(it - times.begin());
  const double span = times[next] - times[next - 1];
  return {next - 1, next, span > 0.0 ? (time - times[next - 1]) / span : 0.0, span};
}

// glTF 2.0, Appendix C: p(u) = h00 v0 + h10 span b0 + h01 v1 + h11 span a1, with b0 the out-tangent of key
// k and a1 the in-tangent of key k + 1.
template <class V>
V hermite(const V& v0, const V& b0, const V& v1, const V& a1, double u, double span) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * v0 + (u3 - 2 * u2 + u) * span * b0 + (-2 * u3 + 3 * u2) * v1 +
         (u3 - u2) * span * a1;
}

Eigen::Vector3d sample_vector(const Track<Eigen::Vector3d>& track, double time) {
  const Segment s = find_segment(track.times, time);
  switch (track.interpolation) {
    case Interpolation::Step:
      return track.values[s.k];
    case Interpolation::Linear:
      return (1.0 - s.u) * track.values[s.k] + s.u * track.values[s.next];
    case Interpolation::CubicSpline:
      if (s.next == s.k) return track.values[3 * s.k + 1];
      return hermite(track.values[3 * s.k + 1], track.values[3 * s.k + 2], track.values[3 * s.next + 1],
                     track.values[3 * s.next], s.u, s.span);
  }
  return track.values[s.k];
}

Eigen::Quaterniond sample_rotation(const Track<Eigen::Quaterniond>& track, double time) {
  const Segment s = find_segment(track.times, time);
  switch (track.interpolation) {
    case Interpolation::Step:
      return track.values[s.k];
    case Interpolation::Linear:
      return slerp_shortest(track.values[s.k], track.values[s.next], s.u);
    case Interpolation::CubicSpline: {
      if (s.next == s.k) return track.values[3 * s.k + 1].normalized();
      const Eigen::Vector4d q = hermite(track.values[3 * s.k + 1].coeffs(), track.values[3 * s.k + 2].coeffs(),
                                        track.values[3 * s.next + 1].coeffs(), track.values[3 * s.next].coeffs(),
                                        s.u, s.span);
      return Eigen::Quaterniond(q.normalized());
    }
  }
  return track.values[s.k];
}

bool all_finite(const Eigen::Vector3d& v) { return v.allFinite(); }
bool all_finite(const Eigen::Quaterniond& q) { return q.coeffs().allFinite(); }

template <class V>
std::string check_track(const Track<V>& track, int joint, const char* what) {
  if (track.empty()) return {};
  const std::size_t per_key = track.interpolation == Interpolation::CubicSpline ? 3 : 1;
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

std::string validate_keyframe_clip(const KeyframeClip& clip, int joint_count) {
  if (static_cast<int>(clip.joints.size()) != joint_count)
    return fmt::format("clip \"{}\" has tracks for {} joints, the skeleton {}", clip.name, clip.joints.size(),
                       joint_count);
  for (int j = 0; j < joint_count; ++j) {
    const JointTracks& t = clip.joints[j];
    for (const std::string& problem : {check_track(t.translation, j, "translation"),
                                       check_track(t.rotation, j, "rotation"), check_track(t.scale, j, "scale")})
      if (!problem.empty()) return fmt::format("clip \"{}\": {}", clip.name, problem);
  }
  return {};
}

bool KeyframeSamplingJob::validate() const {
  return skeleton != nullptr && clip != nullptr && output != nullptr &&
         static_cast<int>(clip->joints.size()) == skeleton->joint_count() &&
         output->joint_count() == skeleton->joint_count() &&
         output->translations.size() == output->rotations.size();
}

bool KeyframeSamplingJob::run() const {
  if (!validate()) return false;
  double t = std::isfinite(time) ? time : 0.0;
  if (wrap == WrapMode::Loop && clip->duration > 0.0) {
    t = std::fmod(t, clip->duration);
    if (t < 0.0) t += clip->duration;
  }
  const int n = skeleton->joint_count();
  bool scaled = false;
  for (int j = 0; j < n; ++j) {
    const JointTracks& tracks = clip->joints[j];
    const Joint& joint = skeleton->joint(j);
    output->translations[j] = tracks.translation.empty() ? joint.offset : sample_vector(tracks.translation, t);
    output->rotations[j] = tracks.rotation.empty() ? joint.rest_rotation : sample_rotation(tracks.rotation, t);
    scaled = scaled || !tracks.scale.empty() || joint.rest_scale != Eigen::Vector3d::Ones();
  }
  output->scales.clear();
  if (scaled)
    for (int j = 0; j < n; ++j)
      output->scales.push_back(clip->joints[j].scale.empty() ? skeleton->joint(j).rest_scale
                                                             : sample_vector(clip->joints[j].scale, t));
  return true;
}

}  // namespace marionette
