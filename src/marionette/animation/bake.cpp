#include "marionette/animation/bake.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "marionette/animation/pose_keys_animation.hpp"

namespace marionette {
namespace {

// 0, 1/fps, ... and the clip's end when it falls between frames.
std::vector<double> sample_times(double duration, double fps) {
  std::vector<double> times;
  const int frames = baked_frame_count(duration, fps);
  for (int f = 0; f < frames; ++f) times.push_back(f / fps);
  if (duration - times.back() > kSameKeyTime) times.push_back(duration);
  return times;
}

}  // namespace

int baked_frame_count(double duration, double fps) {
  const double frames = std::floor(duration * fps + 1e-6) + 1.0;
  if (!(fps > 0.0) || !(frames <= kMaxBakedSamples))
    throw std::invalid_argument(fmt::format("{} s at {} fps is more than {} samples", duration, fps, kMaxBakedSamples));
  return static_cast<int>(frames);
}

RawTrackClip keys_to_track_clip(const Skeleton& skeleton, const RawPoseKeys& keys, double fps,
                                TrackInterpolation interpolation) {
  const int n = skeleton.joint_count();
  RawTrackClip out;
  out.name = keys.name;
  out.duration = keys.duration();
  const std::vector<double> times = sample_times(out.duration, fps);
  out.joints.resize(static_cast<std::size_t>(n));
  for (RawJointTracks& tracks : out.joints) {
    tracks.translation = {interpolation, times, {}};
    tracks.rotation = {interpolation, times, {}};
  }
  const PoseKeysAnimation animation = PoseKeysBuilder{}(skeleton, keys);
  Pose pose(n), unused(n);
  // The cubic form's tangents: the curve's one-sided derivatives, so that a key where the velocity jumps (a
  // hold, a linear segment) keeps both of its sides.
  PoseKeysSamplingJob::Velocity before, after;
  const bool cubic = interpolation == TrackInterpolation::CubicSpline;
  std::vector<Eigen::Quaterniond> previous(static_cast<std::size_t>(n), Eigen::Quaterniond::Identity());
  for (std::size_t k = 0; k < times.size(); ++k) {
    PoseKeysSamplingJob{&animation, times[k], &pose, cubic ? &after : nullptr, SampleSide::After}.run();
    if (cubic) PoseKeysSamplingJob{&animation, times[k], &unused, &before, SampleSide::Before}.run();
    for (int j = 0; j < n; ++j) {
      RawJointTracks& tracks = out.joints[static_cast<std::size_t>(j)];
      // One hemisphere along the track: glTF interpolates the coefficients as stored.
      Eigen::Quaterniond q = pose.rotations[j];
      const double sign = k > 0 && q.dot(previous[static_cast<std::size_t>(j)]) < 0.0 ? -1.0 : 1.0;
      q.coeffs() *= sign;
      previous[static_cast<std::size_t>(j)] = q;
      const Eigen::Vector3d& p = pose.translations[j];
      if (!cubic) {
        tracks.rotation.values.push_back(q);
        tracks.translation.values.push_back(p);
        continue;
      }
      tracks.rotation.values.insert(tracks.rotation.values.end(),
                                    {Eigen::Quaterniond(Eigen::Vector4d(sign * before.rotations[j])), q,
                                     Eigen::Quaterniond(Eigen::Vector4d(sign * after.rotations[j]))});
      tracks.translation.values.insert(tracks.translation.values.end(),
                                       {before.translations[j], p, after.translations[j]});
    }
  }
  return out;
}

RawPoseKeys keys_from_clip(const Skeleton& skeleton, const Clip& clip, double fps, bool loop) {
  RawPoseKeys out;
  out.name = clip.name();
  out.fps = fps;
  out.loop = loop;
  out.length = clip.duration();
  const ClipPlayer player(skeleton, clip);
  for (double t : sample_times(out.length, fps)) {
    PoseKey key;
    key.time = t;
    key.pose = Pose(skeleton.joint_count());
    player.sample(t, WrapMode::Clamp, key.pose);
    key.pose.scales.clear();
    out.keys.push_back(std::move(key));
  }
  return out;
}

}  // namespace marionette
