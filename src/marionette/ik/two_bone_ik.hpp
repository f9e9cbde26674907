#pragma once
// Analytic inverse kinematics of a two-bone chain (hip, knee, ankle; shoulder, elbow, wrist): the tip is put
// on the target in closed form, for foot locking at a few microseconds per leg.
//
//  - The knee's angle comes from the law of cosines, the distance to the target clamped to what the chain
//    reaches: at least |upper - lower| (folded), at most max_extension of the straight chain's length, so that
//    a leg near full stretch does not pop. The knee turns about its hinge, the normal of the plane the chain
//    bends in; a straight (or fully folded) chain has no such plane and bends about the knee's own x axis, in
//    model space, made perpendicular to the upper bone (the hinge of most rigs).
//  - Then the root turns by the shortest arc that points the tip at the target; the tip ends on the line from
//    the root to the target. With a pole, the chain then turns about that line to put the knee on the pole's
//    side; without one, the bend plane is kept (exactly so for a target in it).
//  - The tip's model rotation is kept: its local rotation is set so that the foot's orientation does not
//    change.
// The turns are applied in model space and written back as local rotations through the rotation part of
// each parent's model transform (its columns normalised): exact where the ancestors' scale is uniform or
// the pose has none, as in every rig Marionette reads in practice.
#include <optional>
#include <span>

#include <Eigen/Geometry>

#include "marionette/math/transform.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

struct TwoBoneIkJob {
  const Skeleton* skeleton = nullptr;
  // Upper bone, lower bone (knee) and tip (ankle): mid's parent is root, tip's parent is mid.
  int root = -1, mid = -1, tip = -1;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // where the tip should be, model space
  // The direction the knee bends towards, a point in model space; without it the current bend plane is kept.
  std::optional<Eigen::Vector3d> pole;
  // The fraction of the chain's full length (upper + lower) the solve may straighten to, in (0, 1].
  double max_extension = 0.999;
  Pose* pose = nullptr;  // the local rotations of root, mid and tip are changed
  // In: the model transforms of `pose` (LocalToModelJob); out: updated for root's whole subtree.
  std::span<Transform> model;

  // Indices in range with the parent relations above, buffers sized to the skeleton, a finite target and
  // pole, max_extension in (0, 1], and both bones of non-zero length in `model`.
  bool validate() const;
  // Returns false, changing nothing, when validate() fails. Allocates nothing.
  bool run() const;
};

}  // namespace marionette
