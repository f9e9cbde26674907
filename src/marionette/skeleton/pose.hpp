#pragma once
// A pose: each joint's local rotation and translation relative to its parent, P_i = [R_i | t_i].
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "marionette/skeleton/channel_layout.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

struct Pose {
  std::vector<Eigen::Quaterniond> rotations;
  std::vector<Eigen::Vector3d> translations;
  // Empty for a pose without scale (all of BVH), so that its forward kinematics does no scaling; otherwise
  // one per joint, P_i = [R_i S_i | t_i].
  std::vector<Eigen::Vector3d> scales;

  explicit Pose(int joint_count = 0)
      : rotations(joint_count, Eigen::Quaterniond::Identity()), translations(joint_count, Eigen::Vector3d::Zero()) {}
  int joint_count() const { return static_cast<int>(rotations.size()); }
};

// Every joint at its rest transform: for BVH every rotation zero and every translation the OFFSET, the bind
// pose. Scales are filled only when some joint's rest scale is not one.
Pose rest_pose(const Skeleton& skeleton);

// The pose a motion row laid out by `layout` describes (degrees and file units): R = R(a1) R(a2) R(a3) over the
// joint's rotation channels in their order, and each position channel replaces that component of the OFFSET.
// Throws std::invalid_argument when the layout, row or pose does not fit the skeleton.
void pose_from_channels(const Skeleton& skeleton, const ChannelLayout& layout, std::span<const double> row, Pose& out);

// The rotation one joint's channels describe (`values`, one per channel), for editing a single joint.
Eigen::Quaterniond joint_rotation_from_channels(std::span<const Channel> channels, std::span<const double> values);

}  // namespace marionette
