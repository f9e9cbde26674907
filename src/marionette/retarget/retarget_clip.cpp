#include "marionette/retarget/retarget_clip.hpp"

#include <algorithm>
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

RetargetedFrames retarget_clip(const RetargetRig& rig, const Clip& clip, const RetargetClipOptions& options) {
  const int frames = baked_frame_count(clip.duration(), options.fps);
  const ClipPlayer player(*rig.source, clip);
  std::vector<Pose> source(static_cast<std::size_t>(frames), Pose(rig.source->joint_count()));
  for (int f = 0; f < frames; ++f)
    if (!player.sample(f / options.fps, WrapMode::Clamp, source[f]))
      throw std::invalid_argument("retarget_clip: the clip does not fit the source skeleton");

  // The source's contacts, from its feet's world positions.
  RetargetedFrames out;
  RetargetWorkspace workspace;
  std::array<std::vector<Eigen::Vector3d>, 2> feet;
  for (int f = 0; f < frames; ++f) {
    workspace.source_model.resize(static_cast<std::size_t>(rig.source->joint_count()));
    LocalToModelJob{rig.source, &source[f], Transform::Identity(), workspace.source_model}.run();
    for (int side = 0; side < 2; ++side)
      if (rig.source_feet[side] >= 0) feet[side].push_back(workspace.source_model[rig.source_feet[side]].translation());
  }
  for (int side = 0; side < 2; ++side)
    out.contacts[side] = rig.source_feet[side] >= 0
                             ? foot_contacts(feet[side], rig.source_up, rig.source_leg_length, options.fps)
                             : std::vector<char>(static_cast<std::size_t>(frames), 0);

  out.keys.name = clip.name();
  out.keys.fps = options.fps;
  out.keys.length = clip.duration();
  std::array<FootPlant, 2> plants;
  Pose pose(rig.target->joint_count());
  for (int f = 0; f < frames; ++f) {
    // A plant begins where the retargeted foot is at the contact's first frame.
    RetargetJob{&rig, &source[f], {}, &workspace, &pose}.run();
    for (int side = 0; side < 2; ++side) {
      const bool contact = options.plant_feet && rig.target_feet[side] >= 0 && out.contacts[side][f];
      if (contact && !plants[side].planted)
        plants[side].position = workspace.target_model[rig.target_feet[side]].translation();
      plants[side].planted = contact;
    }
    if (plants[0].planted || plants[1].planted) RetargetJob{&rig, &source[f], plants, &workspace, &pose}.run();
    out.keys.keys.push_back({f / options.fps, pose, KeyInterpolation::Linear});
  }
  return out;
}

}  // namespace marionette
