#include "marionette/skeleton/pose.hpp"

#include <stdexcept>

#include "marionette/math/transform.hpp"

namespace marionette {

Pose rest_pose(const Skeleton& skeleton) {
  Pose pose(skeleton.joint_count());
  bool scaled = false;
  for (int i = 0; i < skeleton.joint_count(); ++i) {
    const Joint& joint = skeleton.joint(i);
    pose.translations[i] = joint.offset;
    pose.rotations[i] = joint.rest_rotation;
    scaled = scaled || joint.rest_scale != Eigen::Vector3d::Ones();
  }
  if (scaled)
    for (int i = 0; i < skeleton.joint_count(); ++i) pose.scales.push_back(skeleton.joint(i).rest_scale);
  return pose;
}

Eigen::Quaterniond joint_rotation_from_channels(std::span<const Channel> channels, std::span<const double> values) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (std::size_t c = 0; c < channels.size(); ++c)
    if (is_rotation(channels[c]))
      q = q *
          Eigen::Quaterniond(Eigen::AngleAxisd(values[c] * kDegreesToRadians, unit_axis(channel_axis(channels[c]))));
  return q;
}

void pose_from_channels(const Skeleton& skeleton, const ChannelLayout& layout, std::span<const double> row, Pose& out) {
  if (layout.joint_count() != skeleton.joint_count() || static_cast<int>(row.size()) != layout.channel_count() ||
      out.joint_count() != skeleton.joint_count())
    throw std::invalid_argument("pose_from_channels: layout, row or pose does not match the skeleton");
  for (int i = 0; i < skeleton.joint_count(); ++i) {
    const Joint& joint = skeleton.joint(i);
    const std::span<const Channel> channels = layout.channels(i);
    const auto values = row.subspan(layout.offset(i), channels.size());
    Eigen::Vector3d t = joint.offset;
    for (std::size_t c = 0; c < channels.size(); ++c)
      if (!is_rotation(channels[c])) t[static_cast<int>(channel_axis(channels[c]))] = values[c];
    out.translations[i] = t;
    out.rotations[i] = joint_rotation_from_channels(channels, values);
  }
}

}  // namespace marionette
