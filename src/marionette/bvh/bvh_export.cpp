// Pose keys written as BVH: the channels a pose takes, the skeleton they are written on, the baked motion.
#include <cmath>
#include <optional>

#include "marionette/animation/bake.hpp"
#include "marionette/animation/pose_keys_animation.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/math/transform.hpp"

namespace marionette {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// Degrees in (-180, 180] etc. nearest `reference`, one angle at a time: a whole turn about any one axis of an
// Euler triple leaves the rotation as it is.
Vector3d unwrap_degrees(Vector3d angles, const Vector3d& reference) {
  for (int k = 0; k < 3; ++k) angles[k] = unwrap_angle(angles[k], reference[k], 360.0);
  return angles;
}

// The Euler angles (degrees) of q in `order`, of the two solutions the one nearest `reference` when given.
Vector3d euler_degrees_near(const Quaterniond& q, EulerOrder order, const std::optional<Vector3d>& reference) {
  const Vector3d first = quaternion_to_euler(q, order) / kDegreesToRadians;
  if (!reference) return first;
  // The other solution of the same rotation: (a + 180, 180 - b, c + 180), or (a + 180, -b, c + 180) for
  // proper Euler orders.
  const Vector3d second(first[0] + 180.0, (order.is_proper() ? 0.0 : 180.0) - first[1], first[2] + 180.0);
  const Vector3d a = unwrap_degrees(first, *reference), b = unwrap_degrees(second, *reference);
  return (a - *reference).squaredNorm() <= (b - *reference).squaredNorm() ? a : b;
}

}  // namespace

std::vector<double> channels_from_pose(const ChannelLayout& layout, const Pose& pose,
                                       std::span<const double> previous_row) {
  std::vector<double> row(static_cast<std::size_t>(layout.channel_count()), 0.0);
  const bool continuous = static_cast<int>(previous_row.size()) == layout.channel_count();
  for (int j = 0; j < layout.joint_count(); ++j) {
    const std::span<const Channel> channels = layout.channels(j);
    const auto first = static_cast<std::size_t>(layout.offset(j));
    std::vector<std::size_t> rotation_slots;
    for (std::size_t c = 0; c < channels.size(); ++c) {
      if (is_rotation(channels[c]))
        rotation_slots.push_back(first + c);
      else
        row[first + c] = pose.translations[j][static_cast<int>(channel_axis(channels[c]))];
    }
    if (rotation_slots.empty()) continue;
    const std::vector<Axis> axes = layout.rotation_axes(j);
    // Without a full Euler order: the order that starts with the joint's axes, the angles it has no channel
    // for left out.
    EulerOrder order = editing_order(&layout, j);
    if (!layout.euler_order(j)) {
      const Axis a0 = axes[0];
      const Axis a1 = axes.size() > 1 && axes[1] != a0 ? axes[1] : static_cast<Axis>((static_cast<int>(a0) + 1) % 3);
      order.axes = {a0, a1, static_cast<Axis>(3 - static_cast<int>(a0) - static_cast<int>(a1))};
    }
    std::optional<Vector3d> reference;
    if (continuous) {
      Vector3d r = Vector3d::Zero();
      for (std::size_t k = 0; k < rotation_slots.size() && k < 3; ++k)
        r[static_cast<int>(k)] = previous_row[rotation_slots[k]];
      reference = r;
    }
    const Vector3d angles = euler_degrees_near(pose.rotations[j], order, reference);
    for (std::size_t k = 0; k < rotation_slots.size(); ++k)
      row[rotation_slots[k]] = k < 3 && (k == 0 || axes[k] == order.axes[k]) ? angles[static_cast<int>(k)] : 0.0;
  }
  return row;
}

Skeleton bvh_export_skeleton(const Skeleton& skeleton) {
  Skeleton out;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    Joint joint = skeleton.joint(j);
    joint.rest_rotation = Quaterniond::Identity();
    joint.rest_scale = Vector3d::Ones();
    out.add_joint(std::move(joint));
  }
  for (const EndSite& site : skeleton.end_sites()) out.add_end_site(site);
  return out;
}

ChannelLayout bvh_export_layout(const Skeleton& skeleton, const ChannelLayout* layout, const RawPoseKeys& clip) {
  using C = Channel;
  ChannelLayout out;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joint(j);
    bool moved = joint.parent < 0;
    for (const PoseKey& key : clip.keys)
      moved = moved || (key.pose.translations[j] - joint.offset).norm() > 1e-9 * (1.0 + joint.offset.norm());
    std::vector<Channel> channels, rotations, positions;
    if (layout != nullptr) channels.assign(layout->channels(j).begin(), layout->channels(j).end());
    for (Channel c : channels) (is_rotation(c) ? rotations : positions).push_back(c);
    if (layout == nullptr || !layout->euler_order(j)) {
      rotations.clear();
      for (Axis axis : editing_order(layout, j).axes)
        rotations.push_back(static_cast<Channel>(static_cast<int>(C::Xrotation) + static_cast<int>(axis)));
      channels = positions;
      channels.insert(channels.end(), rotations.begin(), rotations.end());
    }
    if (moved && positions.size() != 3) {
      channels = {C::Xposition, C::Yposition, C::Zposition};
      channels.insert(channels.end(), rotations.begin(), rotations.end());
    }
    out.add_joint(std::move(channels));
  }
  return out;
}

ChannelClip keys_to_channel_clip(const Skeleton& skeleton, const RawPoseKeys& clip, const ChannelLayout& export_layout,
                                 double fps) {
  ChannelClip out;
  out.name = clip.name;
  out.layout = export_layout;
  out.frame_time = 1.0 / fps;
  out.frame_count = baked_frame_count(clip.duration(), fps);
  out.values.reserve(static_cast<std::size_t>(out.frame_count) * static_cast<std::size_t>(out.channel_count()));
  const PoseKeysAnimation animation = PoseKeysBuilder{}(skeleton, clip);
  Pose pose(skeleton.joint_count());
  std::vector<double> previous;
  for (int f = 0; f < out.frame_count; ++f) {
    PoseKeysSamplingJob{&animation, f / fps, &pose}.run();
    std::vector<double> row = channels_from_pose(export_layout, pose, previous);
    out.values.insert(out.values.end(), row.begin(), row.end());
    previous = std::move(row);
  }
  return out;
}

}  // namespace marionette
