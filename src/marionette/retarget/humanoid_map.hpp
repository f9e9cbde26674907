#pragma once
// A humanoid map: which joints of a skeleton play the fixed roles of a human body (hips, spine, neck, head,
// and per side shoulder, upper arm, forearm, hand, upper leg, lower leg, foot, toes), so that motion moves
// between skeletons whose joints have other names, counts and frames.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "marionette/animation/clip.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

enum class HumanoidRole : int {
  Hips,
  Spine,  // a chain: the hips' child up to the chest, where the arms and neck branch (inclusive)
  Neck,   // a chain: the chest's child up to the head (exclusive); may be empty
  Head,
  LeftShoulder,
  LeftUpperArm,
  LeftForearm,
  LeftHand,
  RightShoulder,
  RightUpperArm,
  RightForearm,
  RightHand,
  LeftUpperLeg,
  LeftLowerLeg,
  LeftFoot,
  LeftToes,
  RightUpperLeg,
  RightLowerLeg,
  RightFoot,
  RightToes,
};
inline constexpr int kHumanoidRoleCount = static_cast<int>(HumanoidRole::RightToes) + 1;

// "hips", "spine", "left_upper_arm", ...: the names of the map file.
std::string_view humanoid_role_name(HumanoidRole role);
std::optional<HumanoidRole> parse_humanoid_role(std::string_view name);
// Spine and Neck hold any number of joints, in order from the body's centre outwards; the others one or none.
bool is_chain_role(HumanoidRole role);
// What retargeting needs: hips, a spine, the head and both legs' upper and lower joints.
bool is_core_role(HumanoidRole role);

enum class BodySide : int { Left, Right };
// The limbs' roles of one side, by the left side's role: mirrored(LeftHand, Right) is RightHand.
HumanoidRole sided(HumanoidRole left_role, BodySide side);

struct HumanoidMap {
  std::array<std::vector<int>, kHumanoidRoleCount> roles;  // joint indices per role

  // The role's joint (a chain: its last joint), or -1 when unmapped.
  int joint(HumanoidRole role) const;
  std::span<const int> chain(HumanoidRole role) const { return roles[static_cast<int>(role)]; }
  bool has(HumanoidRole role) const { return !chain(role).empty(); }
  // The core roles without a joint, in role order.
  std::vector<HumanoidRole> missing_core_roles() const;
};

// The first problem with `map` on `skeleton` as text, empty when there is none: every joint index in range,
// a joint in one role at most, a single role one joint at most.
std::string validate_humanoid_map(const Skeleton& skeleton, const HumanoidMap& map);

struct HumanoidDetection {
  HumanoidMap map;
  // Why roles stayed empty or what the names and the rest pose disagreed on (the pose wins), for users.
  std::vector<std::string> notes;
};

// Finds the map from the skeleton's topology and its reference pose (the rest pose, or a frame that holds a
// T-pose), with names only as hints:
//  - the hips are the shallowest joint with three or more long branches (a tenth of the body's size), the
//    chest the shallowest such joint in the one branch that holds another; up is hips to chest;
//  - the legs are the two other branches of the hips that point down most (refused when they do not point
//    down: a quadruped), the neck the chest's branch that points up most, the arms the two most lateral
//    others;
//  - along a limb (following the longest branch), the two longest consecutive bones are the upper arm and
//    forearm (upper and lower leg); the joint before them is the shoulder, the ones after the hand (foot) and
//    toes; a limb of one joint is only a hand (foot);
//  - the head is the neck branch's joint named "head" (any prefix such as "mixamorig:"), else its last joint;
//  - left is up x forward, forward the direction the feet point to the toes; without toes the names' sides
//    decide (Left/L/_l/.L), and without those the sides stay empty.
HumanoidDetection detect_humanoid_map(const Skeleton& skeleton, const Pose& reference);

struct HumanoidReference {
  Pose pose;
  std::optional<double> time;  // the clip's time the pose is from; none for the rest pose
  HumanoidDetection detection;
};
// The reference pose a map is found on: the clip at `time` where given, else the rest pose; but where the
// rest pose gives no map with every core role and the clip's first frame does (Bandai's rest pose lays
// every bone along x; Greenman's spreads the legs sideways), that frame.
HumanoidReference find_humanoid_reference(const Skeleton& skeleton, const Clip* clip, std::optional<double> time);

// The side a joint's name says it is on (LeftArm, LThumb, thigh_l, Arm.L, mixamorig:LeftHand), if any.
std::optional<BodySide> name_side(std::string_view joint_name);

}  // namespace marionette
