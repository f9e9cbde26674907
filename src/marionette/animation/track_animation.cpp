#include "marionette/animation/track_animation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <span>
#include <stdexcept>
#include <utility>

namespace marionette {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// The key segment holding `time`: keys k and k + 1, u in [0, 1] between them (next == k at the ends).
struct Segment {
  std::size_t k = 0;
  std::size_t next = 0;
  double u = 0.0;
  double span = 0.0;  // seconds between the two keys
};

// The segment std::upper_bound finds (the first key after `time` is `next`), found from an even key spacing
// `step` when there is one: the guess is within a key or two of it and the two loops end there.
Segment find_segment(std::span<const double> times, double step, double time) {
  const std::size_t last = times.size() - 1;
  if (time <= times.front()) return {0, 0, 0.0, 0.0};
  if (time >= times.back()) return {last, last, 0.0, 0.0};
  std::size_t next = 0;
  if (step > 0.0) {
    next = std::clamp(static_cast<std::size_t>((time - times.front()) / step) + 1, std::size_t{1}, last);
    while (times[next] <= time) ++next;     // ends: times.back() > time
    while (times[next - 1] > time) --next;  // ends: times.front() < time
  } else {
    next = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), time) - times.begin());
  }
  const double span = times[next] - times[next - 1];
  return {next - 1, next, span > 0.0 ? (time - times[next - 1]) / span : 0.0, span};
}

// glTF 2.0, Appendix C: p(u) = h00 v0 + h10 span b0 + h01 v1 + h11 span a1, with b0 the out-tangent of key
// k and a1 the in-tangent of key k + 1.
template <class V>
V hermite(const V& v0, const V& b0, const V& v1, const V& a1, double u, double span) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * v0 + (u3 - 2 * u2 + u) * span * b0 + (-2 * u3 + 3 * u2) * v1 + (u3 - u2) * span * a1;
}

Vector3d sample_vector(const Vector3d* v, TrackInterpolation interpolation, const Segment& s) {
  switch (interpolation) {
    case TrackInterpolation::Step: return v[s.k];
    case TrackInterpolation::Linear: return (1.0 - s.u) * v[s.k] + s.u * v[s.next];
    case TrackInterpolation::CubicSpline:
      if (s.next == s.k) return v[3 * s.k + 1];
      return hermite(v[3 * s.k + 1], v[3 * s.k + 2], v[3 * s.next + 1], v[3 * s.next], s.u, s.span);
  }
  return v[s.k];
}

Quaterniond sample_rotation(const Quaterniond* q, const SlerpArc* arcs, TrackInterpolation interpolation,
                            const Segment& s) {
  switch (interpolation) {
    case TrackInterpolation::Step: return q[s.k];
    case TrackInterpolation::Linear:
      if (s.next == s.k) return q[s.k].normalized();
      return slerp(q[s.k], q[s.next], arcs[s.k], s.u);
    case TrackInterpolation::CubicSpline: {
      if (s.next == s.k) return q[3 * s.k + 1].normalized();
      const Eigen::Vector4d c = hermite(q[3 * s.k + 1].coeffs(), q[3 * s.k + 2].coeffs(), q[3 * s.next + 1].coeffs(),
                                        q[3 * s.next].coeffs(), s.u, s.span);
      return Quaterniond(c.normalized());
    }
  }
  return q[s.k];
}

// The even key spacing of `times` when every key lies within half of it of the grid, else 0.
double even_step(std::span<const double> times) {
  if (times.size() < 2) return 0.0;
  const double step = (times.back() - times.front()) / static_cast<double>(times.size() - 1);
  if (!(step > 0.0)) return 0.0;
  for (std::size_t k = 0; k < times.size(); ++k)
    if (!(std::abs(times[k] - (times.front() + static_cast<double>(k) * step)) <= 0.5 * step)) return 0.0;
  return step;
}

struct TimesLess {
  bool operator()(std::span<const double> a, std::span<const double> b) const {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end());
  }
};

}  // namespace

TrackAnimation TrackAnimationBuilder::operator()(const Skeleton& skeleton, const RawTrackClip& clip) const {
  if (const std::string problem = validate_track_clip(clip, skeleton.joint_count()); !problem.empty())
    throw std::invalid_argument(problem);
  using Target = TrackAnimation::Target;
  TrackAnimation out;
  out.duration_ = clip.duration;
  out.rest_ = rest_pose(skeleton);
  bool scaled = !out.rest_.scales.empty();

  // Every track with keys, with the index of its key times among the distinct ones.
  std::map<std::span<const double>, std::size_t, TimesLess> timeline_of;
  std::vector<std::pair<std::size_t, TrackAnimation::Track>> keyed;
  const auto add = [&](int joint, Target target, const auto& raw) {
    if (raw.empty()) return;
    const auto it = timeline_of.try_emplace(std::span<const double>(raw.times), timeline_of.size()).first;
    keyed.push_back({it->second, {joint, target, raw.interpolation}});
  };
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const RawJointTracks& tracks = clip.joints[j];
    add(j, Target::Translation, tracks.translation);
    add(j, Target::Rotation, tracks.rotation);
    add(j, Target::Scale, tracks.scale);
    scaled = scaled || !tracks.scale.empty();
  }
  if (scaled && out.rest_.scales.empty()) out.rest_.scales.assign(skeleton.joint_count(), Vector3d::Ones());
  std::vector<std::span<const double>> times_of(timeline_of.size());
  for (const auto& [times, index] : timeline_of) times_of[index] = times;
  std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });

  for (std::size_t i = 0; i < keyed.size(); ++i) {
    auto [timeline, track] = keyed[i];
    if (i == 0 || keyed[i - 1].first != timeline) {
      const std::span<const double> times = times_of[timeline];
      out.timelines_.push_back({out.times_.size(), times.size(), even_step(times), out.tracks_.size(), 0});
      out.times_.insert(out.times_.end(), times.begin(), times.end());
    }
    ++out.timelines_.back().track_count;
    const RawJointTracks& raw = clip.joints[track.joint];
    if (track.target == Target::Rotation) {
      track.first_value = out.rotations_.size();
      out.rotations_.insert(out.rotations_.end(), raw.rotation.values.begin(), raw.rotation.values.end());
      if (track.interpolation == TrackInterpolation::Linear) {
        // Each key in its predecessor's hemisphere, so that the precomputed arc is the shortest path.
        const std::span<Quaterniond> keys(out.rotations_.begin() + static_cast<std::ptrdiff_t>(track.first_value),
                                          raw.rotation.values.size());
        track.first_arc = out.arcs_.size();
        for (std::size_t k = 1; k < keys.size(); ++k) {
          if (keys[k].dot(keys[k - 1]) < 0.0) keys[k].coeffs() = -keys[k].coeffs();
          out.arcs_.push_back(slerp_arc(keys[k - 1], keys[k]));
        }
      }
    } else {
      const std::vector<Vector3d>& values =
          track.target == Target::Translation ? raw.translation.values : raw.scale.values;
      track.first_value = out.vectors_.size();
      out.vectors_.insert(out.vectors_.end(), values.begin(), values.end());
    }
    out.tracks_.push_back(track);
  }
  return out;
}

bool TrackSamplingJob::validate() const {
  return animation != nullptr && output != nullptr && output->joint_count() == animation->joint_count() &&
         output->translations.size() == output->rotations.size();
}

bool TrackSamplingJob::run() const {
  if (!validate()) return false;
  const TrackAnimation& a = *animation;
  double t = std::isfinite(time) ? time : 0.0;
  if (wrap == WrapMode::Loop && a.duration_ > 0.0) {
    t = std::fmod(t, a.duration_);
    if (t < 0.0) t += a.duration_;
  }
  Pose& out = *output;
  out.rotations = a.rest_.rotations;
  out.translations = a.rest_.translations;
  out.scales = a.rest_.scales;
  using Target = TrackAnimation::Target;
  for (const TrackAnimation::Timeline& timeline : a.timelines_) {
    const Segment s = find_segment(std::span<const double>(a.times_).subspan(timeline.first_time, timeline.key_count),
                                   timeline.step, t);
    for (std::size_t i = timeline.first_track; i < timeline.first_track + timeline.track_count; ++i) {
      const TrackAnimation::Track& track = a.tracks_[i];
      switch (track.target) {
        case Target::Translation:
          out.translations[track.joint] = sample_vector(&a.vectors_[track.first_value], track.interpolation, s);
          break;
        case Target::Rotation:
          out.rotations[track.joint] = sample_rotation(&a.rotations_[track.first_value],
                                                       a.arcs_.data() + track.first_arc, track.interpolation, s);
          break;
        case Target::Scale:
          out.scales[track.joint] = sample_vector(&a.vectors_[track.first_value], track.interpolation, s);
          break;
      }
    }
  }
  return true;
}

}  // namespace marionette
