#include "marionette/animation/retarget.hpp"

#include <stdexcept>

#include "marionette/skeleton/pose.hpp"

namespace marionette {

RawTrackClip tracks_from_channels(const Skeleton& skeleton, const ChannelClip& clip) {
  const int n = skeleton.joint_count();
  if (clip.layout.joint_count() != n)
    throw std::invalid_argument("tracks_from_channels: the clip's channel layout does not fit the skeleton");
  RawTrackClip out;
  out.name = clip.name;
  out.duration = clip.duration();
  out.joints.resize(n);
  std::vector<bool> rotates(n), translates(n);
  for (int j = 0; j < n; ++j)
    for (Channel c : clip.layout.channels(j)) (is_rotation(c) ? rotates : translates)[j] = true;
  Pose pose(n);
  for (int f = 0; f < clip.frame_count; ++f) {
    pose_from_channels(skeleton, clip.layout, clip.frame(f), pose);
    const double time = f * clip.frame_time;
    for (int j = 0; j < n; ++j) {
      RawJointTracks& tracks = out.joints[j];
      if (rotates[j]) {
        tracks.rotation.times.push_back(time);
        tracks.rotation.values.push_back(pose.rotations[j]);
      }
      if (translates[j]) {
        tracks.translation.times.push_back(time);
        tracks.translation.values.push_back(pose.translations[j]);
      }
    }
  }
  return out;
}

RetargetedClip retarget_clip_by_name(const Skeleton& source, const Clip& clip, const Skeleton& target) {
  const RawTrackClip converted = clip.channels() ? tracks_from_channels(source, *clip.channels()) : RawTrackClip{};
  const RawTrackClip& keyframes = clip.channels() ? converted : *clip.tracks();
  if (static_cast<int>(keyframes.joints.size()) != source.joint_count())
    throw std::invalid_argument("retarget_clip_by_name: the clip does not match its source skeleton");
  RetargetedClip out;
  out.clip.name = keyframes.name;
  out.clip.duration = keyframes.duration;
  out.clip.joints.resize(target.joint_count());
  for (int j = 0; j < target.joint_count(); ++j) {
    const std::optional<int> from = source.find(target.joint(j).name);
    if (!from) continue;
    out.clip.joints[j] = keyframes.joints[*from];
    ++out.matched_joints;
  }
  return out;
}

}  // namespace marionette
