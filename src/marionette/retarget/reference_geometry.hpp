#pragma once
// A humanoid skeleton in its reference pose, measured as retargeting aligns two rigs (retarget_job.hpp) and as a
// pose prior learned on one rig binds to another (pose_prior/pose_features.hpp): joint positions and world
// rotations, each mapped joint's bone (to the next role along the body) and the body frame.
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "marionette/math/transform.hpp"
#include "marionette/retarget/humanoid_map.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

struct ReferenceGeometry {
  const Skeleton& skeleton;
  const HumanoidMap& map;
  std::vector<Transform> model;           // per joint, in the reference
  std::vector<Eigen::Quaterniond> world;  // per joint, the world rotation without scales

  // Throws std::invalid_argument when `reference` does not fit `skeleton`. Both must outlive this.
  ReferenceGeometry(const Skeleton& skeleton, const HumanoidMap& map, const Pose& reference);

  Eigen::Vector3d at(int joint) const { return model[static_cast<std::size_t>(joint)].translation(); }
  Eigen::Vector3d at(HumanoidRole role) const { return at(map.joint(role)); }

  // Where a joint's bone ends without a next role: its farthest end site, else its farthest child.
  std::optional<Eigen::Vector3d> tip(int joint) const;
  // The joint after chain element `index` of `role` along the body: the next in its chain, the spine's then
  // the neck or head, a limb's next role (shoulder, upper, lower, hand; upper leg, lower leg, foot, toes); or -1.
  int next_joint(HumanoidRole role, std::size_t index) const;
  // The unit bone of chain element `index` of `role`, or none (the hips and head: the body frame aligns them).
  std::optional<Eigen::Vector3d> bone(HumanoidRole role, std::size_t index) const;
  // Columns left, up, forward: up from between the upper legs to the head (the hips joint may lie anywhere:
  // Greenman's is behind the body), left from the right upper leg to the left one.
  Eigen::Matrix3d body_frame() const;
  // Upper leg to the leg's last mapped joint (or the lower leg's tip), the mean of both legs.
  double leg_length() const;
  // Upper arm to forearm to hand, the mean of the arms that map all three; 0 where none does.
  double arm_length() const;
};

// q_i = q_parent(i) r_i: each joint's world rotation, without the scales (uniform in every rig that has any).
void world_rotations(const Skeleton& skeleton, const Pose& pose, std::vector<Eigen::Quaterniond>& out);

// The rotation that turns `from`'s body frame onto `to`'s (columns left, up, forward).
Eigen::Quaterniond body_frame_rotation(const Eigen::Matrix3d& from, const Eigen::Matrix3d& to);

}  // namespace marionette
