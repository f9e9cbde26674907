#pragma once
// Mirror images of poses: the left and right sides swapped and reflected across a vertical plane of the world
// (x -> -x), so that one walk turning left also gives one turning right.
//
// A reflection turns joint j's world rotation into W'_j = M W_m N_j, where m is j's partner on the other side
// (itself on the body's centre line), M the world reflection and N_j a reflection in the joint's own frame
// that maps the partner's axis conventions onto j's. Locally that is R'_j = N_parent R_m N_j and
// t'_j = N_parent t_m (N_parent = M for a root): every joint lands at the mirror image of its partner.
// N_j is the signed permutation (determinant -1) that best maps the partner's child offsets onto j's and,
// among those the offsets allow (a bone along x leaves its twist open), the one under which the partner's
// rotations, averaged over the clips, look most like j's own: left and right swing alike on average.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "marionette/retarget/humanoid_map.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

struct MirrorRig {
  std::vector<int> parents;             // the skeleton's
  std::vector<int> partner;             // per joint: the joint on the other side (itself on the centre line)
  std::vector<Eigen::Matrix3d> frames;  // N_j per joint
  Eigen::Matrix3d world = Eigen::Vector3d(-1.0, 1.0, 1.0).asDiagonal();  // M
};

// Partners from the map's left and right roles, and below each pair their children in order where the two
// have as many; `clips` are poses of `skeleton` (any number, for the average above).
MirrorRig build_mirror_rig(const Skeleton& skeleton, const HumanoidMap& map,
                           std::span<const std::span<const Pose>> clips);

// `out` becomes the mirror image of `pose` (scales dropped; both of skeleton's size).
void mirror_pose(const MirrorRig& rig, const Pose& pose, Pose& out);

}  // namespace marionette
