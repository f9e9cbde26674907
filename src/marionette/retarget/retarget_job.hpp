#pragma once
// Motion from one humanoid skeleton onto another through their humanoid maps (humanoid_map.hpp).
//
// Built once per pair (RetargetRig), from each skeleton's map and reference pose (the rest pose, or a frame
// holding a T-pose):
//  - the body frames: up from between the upper legs to the head, left from the right to the left upper leg,
//    forward = left x up;
//    G turns the target's body frame onto the source's (Z-up onto Y-up, a character facing +x onto one
//    facing +z);
//  - per mapped target joint, the alignment A = (the shortest arc from the target's bone, G-turned, to the
//    source's bone in the reference poses) G, where a joint's bone runs to the next role (upper arm to
//    forearm, the chest to the neck, a hand to its longest child). Then with the source joint's world rotation
//    W_s at a frame and W_s,ref in the reference, the target's is W_t = G^-1 (W_s W_s,ref^-1) A W_t,ref: the
//    source's change from its reference, applied to the target posed like the source's reference. Every
//    mapped bone then points where the source's does, whether the references are a T-pose and an A-pose;
//  - chains of other lengths (3 spine joints onto 1 or 5): target chain joint i of n follows the source
//    chain at (i + 1) / n of its length, the change slerped between the source joints on either side;
//  - the hips move by the source's hips displacement from its reference, G-turned and scaled by the ratio
//    of the legs' lengths (upper leg to the leg's last joint);
//  - unmapped target joints keep their rest rotation; every joint but the hips keeps its rest translation.
// The per-frame job then optionally plants the feet: each given foot target is reached by inverse kinematics
// that turns that leg's upper and lower leg (IkSolveJob), everything else as retargeted. With hand goals, each
// hand is also drawn to the source's hand position relative to its upper arm, turned by G^-1 and scaled by the
// ratio of the arms' lengths, by the forearm and upper arm; the hand keeps its retargeted world rotation. (On
// bones that already point as the source's this changes only how far the arm reaches: a source elbow bent so
// that the hand is at 80% of its arm's reach gives 80% on the target too, whatever the forearm's share.)
#include <array>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "marionette/ik/ik_solve_job.hpp"
#include "marionette/math/transform.hpp"
#include "marionette/retarget/humanoid_map.hpp"
#include "marionette/skeleton/channel_layout.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

// One skeleton as retargeting sees it; the skeleton must outlive the rig built from it.
struct RetargetSkeleton {
  const Skeleton* skeleton = nullptr;
  const HumanoidMap* map = nullptr;
  const Pose* reference = nullptr;  // the pose the map was found on (rest pose or a chosen frame)
  // Its BVH channels, or null (glTF, FBX, COLLADA): the target's give the editing orders of the feet's inverse
  // kinematics. Must outlive the rig too.
  const ChannelLayout* layout = nullptr;
};

struct RetargetRig {
  // How a target joint's rotation is found at a frame.
  struct Driver {
    // The source joints whose world change it follows, slerped by `blend` from first to second (the same
    // joint twice for a plain mapping); -1 for a target joint that keeps its rest rotation.
    int first = -1, second = -1;
    double blend = 0.0;
    // W_t = G^-1 (change) A W_t,ref: `aligned` = A W_t,ref (G^-1 applied at run time).
    Eigen::Quaterniond aligned = Eigen::Quaterniond::Identity();
  };

  const Skeleton* source = nullptr;
  const Skeleton* target = nullptr;
  const ChannelLayout* target_layout = nullptr;  // RetargetSkeleton::layout of the target
  std::vector<Driver> drivers;                   // one per target joint
  // Per source joint: the inverse of its world rotation in the source reference.
  std::vector<Eigen::Quaterniond> source_reference_inverse;
  Eigen::Quaterniond target_from_source = Eigen::Quaterniond::Identity();  // G^-1
  // Root motion's turn: G^-1 with the lean taken out, so that a path on the source's ground stays on the
  // target's (the body frames' up leans with the reference pose).
  Eigen::Quaterniond ground_target_from_source = Eigen::Quaterniond::Identity();
  int source_hips = -1, target_hips = -1;
  Eigen::Vector3d source_hips_reference = Eigen::Vector3d::Zero();  // world position in the reference
  Eigen::Vector3d target_hips_reference = Eigen::Vector3d::Zero();
  // The rigs' verticals: the model axes nearest the body frames' up.
  Eigen::Vector3d source_up = Eigen::Vector3d::UnitY(), target_up = Eigen::Vector3d::UnitY();
  double leg_ratio = 1.0;  // target leg length / source leg length
  double source_leg_length = 0.0, target_leg_length = 0.0;
  Pose target_rest;
  // The feet, left then right, for contacts and planting; -1 where a rig maps none (Greenman, Robot: then
  // that foot is not planted).
  std::array<int, 2> target_feet{-1, -1}, source_feet{-1, -1};
  // The arms, left then right, for hand goals: the upper arm and the hand, -1 where a rig maps no upper arm,
  // forearm or hand (then that hand has no goal).
  std::array<int, 2> target_upper_arms{-1, -1}, target_hands{-1, -1}, source_upper_arms{-1, -1}, source_hands{-1, -1};
  double arm_ratio = 1.0;  // target arm length / source arm length (upper arm to hand, the mean of the arms)
};

// Throws std::invalid_argument when a map does not fit its skeleton (validate_humanoid_map), misses a core
// role, or a reference pose does not fit: callers check user input first.
RetargetRig build_retarget_rig(const RetargetSkeleton& source, const RetargetSkeleton& target);

// Buffers a frame needs, kept between frames so that a frame allocates nothing.
struct RetargetWorkspace {
  std::vector<Transform> source_model;
  std::vector<Eigen::Quaterniond> source_world, target_world;
  std::vector<Transform> target_model;  // after a run: the retargeted pose's, before the feet are planted
  IkWorkspace ik;
  std::vector<IkEffector> effectors;
};

// A foot held where it was when its contact began (target model space).
struct FootPlant {
  bool planted = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct RetargetJob {
  const RetargetRig* rig = nullptr;
  const Pose* source = nullptr;  // a pose of rig->source
  // Left, right: where to hold the target's ankles this frame; empty or unplanted: as retargeted.
  std::span<const FootPlant> plants;
  RetargetWorkspace* workspace = nullptr;  // required
  Pose* output = nullptr;                  // a pose of rig->target, written whole
  // Draw each hand to the source's, relative to the upper arm and scaled by the arms' lengths (see the top).
  bool hand_goals = false;

  bool validate() const;
  // Returns false, writing nothing, when validate() fails.
  bool run() const;
};

}  // namespace marionette
