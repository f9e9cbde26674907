#include "marionette/retarget/retarget_clip.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "marionette/animation/bake.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {

std::vector<char> foot_contacts(std::span<const Eigen::Vector3d> positions, const Eigen::Vector3d& up,
                                double leg_length, double fps) {
  const std::size_t n = positions.size();
  std::vector<char> contact(n, 0);
  if (n == 0) return contact;
  // The ground: the height the foot is at or below a tenth of the time, so that one deep frame (a landing)
  // does not lift every contact off it.
  std::vector<double> heights;
  for (const Eigen::Vector3d& p : positions) heights.push_back(p.dot(up));
  const auto tenth = heights.begin() + static_cast<std::ptrdiff_t>(n / 10);
  std::nth_element(heights.begin(), tenth, heights.end());
  const double ground = *tenth;
  for (std::size_t f = 0; f < n; ++f) {
    const std::size_t before = f > 0 ? f - 1 : f, after = f + 1 < n ? f + 1 : f;
    Eigen::Vector3d step = positions[after] - positions[before];
    step -= step.dot(up) * up;
    const double frames = static_cast<double>(after - before);
    const double speed = frames > 0.0 ? step.norm() * fps / frames : 0.0;
    contact[f] = positions[f].dot(up) - ground < kContactHeight * leg_length && speed < kContactSpeed * leg_length;
  }
  // A touch shorter than kShortestContact is a foot passing slowly at the top of its swing, not a step.
  for (std::size_t begin = 0; begin < n;) {
    std::size_t end = begin;
    while (end < n && contact[end] == contact[begin]) ++end;
    if (contact[begin] && static_cast<double>(end - begin) / fps < kShortestContact)
      std::fill(contact.begin() + static_cast<std::ptrdiff_t>(begin),
                contact.begin() + static_cast<std::ptrdiff_t>(end), 0);
    begin = end;
  }
  return contact;
}

RetargetPlayer::RetargetPlayer(const RetargetRig& rig, const Clip& clip, const RetargetClipOptions& options)
    : rig_(&rig),
      player_(*rig.source, clip),
      options_(options),
      duration_(clip.duration()),
      source_(rig.source->joint_count()),
      scratch_(rig.target->joint_count()) {
  const int frames = baked_frame_count(clip.duration(), options.fps);
  // The source's contacts, from its feet's world positions.
  std::array<std::vector<Eigen::Vector3d>, 2> feet;
  workspace_.source_model.resize(static_cast<std::size_t>(rig.source->joint_count()));
  for (int f = 0; f < frames; ++f) {
    if (!player_.sample(f / options.fps, WrapMode::Clamp, source_))
      throw std::invalid_argument("retarget_clip: the clip does not fit the source skeleton");
    LocalToModelJob{rig.source, &source_, Transform::Identity(), workspace_.source_model}.run();
    for (int side = 0; side < 2; ++side)
      if (rig.source_feet[side] >= 0)
        feet[side].push_back(workspace_.source_model[rig.source_feet[side]].translation());
  }
  for (int side = 0; side < 2; ++side) {
    contacts_[side] = rig.source_feet[side] >= 0
                          ? foot_contacts(feet[side], rig.source_up, rig.source_leg_length, options.fps)
                          : std::vector<char>(static_cast<std::size_t>(frames), 0);
    contact_start_[side].assign(static_cast<std::size_t>(frames), -1);
    for (int f = 0; f < frames; ++f)
      if (contacts_[side][f])
        contact_start_[side][f] = f > 0 && contacts_[side][f - 1] ? contact_start_[side][f - 1] : f;
  }
}

void RetargetPlayer::sample(double time, Pose& output) {
  const double t = std::clamp(time, 0.0, duration_);
  const int frame = std::clamp(static_cast<int>(std::lround(t * options_.fps)), 0, std::max(frame_count() - 1, 0));
  for (int side = 0; side < 2; ++side) {
    const int foot = rig_->target_feet[side];
    const int start = options_.plant_feet && foot >= 0 && frame < frame_count() ? contact_start_[side][frame] : -1;
    if (start >= 0 && planted_from_[side] != start) {  // a new contact: where the foot is at its first frame
      player_.sample(start / options_.fps, WrapMode::Clamp, source_);
      RetargetJob{rig_, &source_, {}, &workspace_, &scratch_}.run();
      plants_[side].position = workspace_.target_model[foot].translation();
    }
    planted_from_[side] = start;
    plants_[side].planted = start >= 0;
  }
  player_.sample(t, WrapMode::Clamp, source_);
  RetargetJob{rig_, &source_, plants_, &workspace_, &output, options_.hand_goals}.run();
}

RetargetedFrames retarget_clip(const RetargetRig& rig, const Clip& clip, const RetargetClipOptions& options) {
  RetargetPlayer player(rig, clip, options);
  RetargetedFrames out;
  out.contacts = player.contacts();
  out.keys.name = clip.name();
  out.keys.fps = options.fps;
  out.keys.length = clip.duration();
  Pose pose(rig.target->joint_count());
  for (int f = 0; f < player.frame_count(); ++f) {
    player.sample(f / options.fps, pose);
    out.keys.keys.push_back({f / options.fps, pose, KeyInterpolation::Linear});
  }
  return out;
}

}  // namespace marionette
