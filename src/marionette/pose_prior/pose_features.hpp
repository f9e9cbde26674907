#pragma once
// The features a pose prior models, one vector per pose:
//  - per feature joint (every joint below the hips), its local rotation relative to the reference pose's, as a
//    rotation vector in world axes at the reference: f_j = log(W_parent,ref L_j L_j,ref^-1 W_parent,ref^-1).
//    Smooth (no Euler singularities), zero at the reference, and the same for rigs whose joint frames differ;
//  - the hips' tilt: log(Y(-heading) W_hips W_hips,ref^-1), the hips' world rotation relative to the
//    reference's with the heading taken out, so the prior does not care which way the body faces;
//  - the hips' height above the reference's, over the leg length.
// A layout names its joints and their humanoid roles and keeps the reference it was made with, so a model
// learned on one rig scores poses of the same rig exactly. It binds to another rig through the humanoid map as
// retargeting would carry the pose (retarget_job.hpp) from the layout's mean pose M (the training frames'
// mean, learn_pose_prior.hpp; the reference where a layout is made from one pose): the other rig's own
// reference is read as M with each mapped bone turned to where that rig's points (the body frames aligned),
// and a pose of that rig as the pose of the layout's rig that retargeting from M would carry onto it. So a
// pose and its retargeted copy have the same features.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "marionette/retarget/humanoid_map.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

// The body parts a GPLVM can model apart (pose_prior.hpp): the hips' features go with the legs; the torso is
// the spine, neck and head; an arm starts at its shoulder.
enum class BodyPart : int { Legs, Torso, LeftArm, RightArm };
inline constexpr int kBodyPartCount = 4;
std::string_view body_part_name(BodyPart part);  // "legs", "torso", "left_arm", "right_arm"
std::optional<BodyPart> parse_body_part(std::string_view name);
// A role's part (the hips': the legs').
BodyPart body_part_of_role(HumanoidRole role);

struct PoseFeatureJoint {
  std::string name;
  std::optional<HumanoidRole> role;
  int role_index = 0;  // place in a chain role (spine, neck) from the hips outwards
  // Its role's part; without a role its parent's (the legs' below the hips): a finger goes with its hand.
  BodyPart part = BodyPart::Legs;
  Eigen::Quaterniond reference_local;         // L_j,ref on the layout's rig
  Eigen::Quaterniond reference_parent_world;  // W_parent,ref there
  // The same in the mean pose M, and its role's bone there, a unit vector in model axes
  // (ReferenceGeometry::bone); no bone without a role or where its end lies on the joint.
  Eigen::Quaterniond mean_local, mean_parent_world;
  std::optional<Eigen::Vector3d> mean_bone;
};

// What another rig aligns to: the mean pose's body frame (ReferenceGeometry::body_frame), its hips' rotation
// and height, and the height of its lowest leg joint (model y), so that another rig's reference is measured
// from its own lowest leg joint, wherever its rest pose stands (CMU's hangs with the hips at the origin).
struct PoseFeatureAlignment {
  Eigen::Matrix3d body_frame = Eigen::Matrix3d::Identity();
  Eigen::Quaterniond hips_world = Eigen::Quaterniond::Identity();
  double hips_height = 0.0;
  double lowest_leg_height = 0.0;
};

struct PoseFeatureLayout {
  std::string hips;
  Eigen::Quaterniond hips_reference_world = Eigen::Quaterniond::Identity();
  double hips_reference_height = 0.0;
  double leg_length = 1.0;
  // None in files before version 3 and for a map without every core role: they bind to their own rig only.
  std::optional<PoseFeatureAlignment> alignment;
  std::vector<PoseFeatureJoint> joints;

  // Where each feature sits: joint j's rotation vector (axis 0 to 2), then the hips' tilt (3) and height.
  static int joint_feature(std::size_t joint, int axis) { return 3 * static_cast<int>(joint) + axis; }
  int hips_feature(int i) const { return joint_feature(joints.size(), i); }
  int dimensions() const { return hips_feature(kHipsFeatures); }
  static constexpr int kHipsFeatures = 4;
};

// The layout of `skeleton` with its reference pose (see find_humanoid_reference), map and mean pose (the
// reference where null); the hips are the map's. Throws std::invalid_argument where the map has no hips or
// legs.
PoseFeatureLayout make_pose_feature_layout(const Skeleton& skeleton, const Pose& reference, const HumanoidMap& map,
                                           const Pose* mean = nullptr);

// The mean pose of `poses` (at least one), what another rig aligns to when a prior binds to it: the data's
// typical pose, not the reference, whichever frame comes first (a dash's crouched start leans 19 degrees
// further than a walk's). Every joint below the hips takes its mean local rotation; the hips their mean tilt
// from `first`'s with each frame's heading taken out, and their mean height; joints above the hips keep
// `first`'s rotations.
Pose training_mean_pose(const Skeleton& skeleton, int hips, std::span<const Pose> poses, const Pose& first);

// A layout bound to a skeleton. The layout's own rig (every layout joint found by name, no other joint below
// the hips) keeps the layout's constants. Another rig's joints are found by their roles in `map`, and the
// constants come from `reference`, the skeleton's own reference pose, aligned to the layout's as the header
// says. Joints found neither way are left out: `present` lists the layout's feature dimensions the binding
// computes, in order.
struct PoseFeatureBinding {
  int joint_count = 0;
  int hips = -1;
  // Per layout joint, the skeleton's joints whose local rotations it measures, from the parent side down to
  // the one that stands for it: f_k = log(pre_k L_1 .. L_r post_k). One joint on the layout's rig; more where
  // this rig has joints between (see bind_pose_features); none where it is left out.
  std::vector<std::vector<int>> chains;
  std::vector<Eigen::Matrix3d> pre, post;
  // The hips' change from the layout's reference: G (W W_ref^-1) G^-1 O with G the turn into the layout's axes
  // and O = W_M,hips W_ref,hips^-1 its mean pose's hips from its reference (both identity on its own rig), and
  // the height's offset (h_M - h_ref) / leg length.
  Eigen::Quaterniond to_layout_axes = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond hips_mean_offset = Eigen::Quaterniond::Identity();
  double height_offset = 0.0;
  Eigen::Quaterniond hips_reference_world_inverse = Eigen::Quaterniond::Identity();
  double hips_reference_height = 0.0, leg_length = 1.0;
  std::vector<int> present;
  std::vector<int> hips_chain;  // the hips and its ancestors, root first

  int dimensions() const { return static_cast<int>(present.size()); }
  bool covers(int joint) const;
};

// Throws std::invalid_argument when the hips are found neither way, or on another rig when `map` misses a core
// role or the layout has no body frame.
PoseFeatureBinding bind_pose_features(const PoseFeatureLayout& layout, const Skeleton& skeleton, const Pose& reference,
                                      const HumanoidMap* map);

// The binding's features of `pose` (binding.dimensions() values).
void pose_features(const PoseFeatureBinding& binding, const Pose& pose, Eigen::VectorXd& out);

// d features / d variables, the variables those of IkPosePrior: [w_0 .. w_{n-1}, t_root]. Sparse: a joint's three
// features depend on the w of its chain only (its own on the layout's rig), the hips' four on the w of the hips and its
// ancestors and on t_root. Kept as blocks: rows [row, row + rows), columns 3 x variable_blocks[k] + (0..2) for block k.
struct FeatureJacobianBlock {
  int row = 0, rows = 0;
  std::vector<int> variable_blocks;  // joint index, or joint_count for t_root
  Eigen::MatrixXd values;            // rows x 3 x variable_blocks.size()
};
void pose_feature_jacobian(const PoseFeatureBinding& binding, const Pose& pose, const Eigen::VectorXd& features,
                           std::vector<FeatureJacobianBlock>& out);

// Features of every frame of `poses`, one row each.
Eigen::MatrixXd pose_feature_rows(const PoseFeatureBinding& binding, std::span<const Pose> poses);

}  // namespace marionette
