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

Eigen::Quaterniond joint_rotation_from_channels(const Joint& joint, std::span<const double> values) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (std::size_t c = 0; c < joint.channels.size(); ++c)
    if (is_rotation(joint.channels[c]))
      q = q * Eigen::Quaterniond(
                  Eigen::AngleAxisd(values[c] * kDegreesToRadians, unit_axis(channel_axis(joint.channels[c]))));
  return q;
}

void pose_from_channels(const Skeleton& skeleton, std::span<const double> row, Pose& out) {
  if (static_cast<int>(row.size()) != skeleton.channel_count() || out.joint_count() != skeleton.joint_count())
    throw std::invalid_argument("pose_from_channels: row or pose does not match the skeleton");
  for (int i = 0; i < skeleton.joint_count(); ++i) {
    const Joint& joint = skeleton.joint(i);
    const auto values = row.subspan(skeleton.channel_offset(i), joint.channels.size());
    Eigen::Vector3d t = joint.offset;
    for (std::size_t c = 0; c < joint.channels.size(); ++c)
      if (!is_rotation(joint.channels[c])) t[static_cast<int>(channel_axis(joint.channels[c]))] = values[c];
    out.translations[i] = t;
    out.rotations[i] = joint_rotation_from_channels(joint, values);
  }
}

}  // namespace marionette
