#pragma once
// Forward kinematics: T_i = T_parent(i) P_i, one pass in parent-before-child order.
#include <span>

#include "marionette/math/transform.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

struct LocalToModelJob {
  const Skeleton* skeleton = nullptr;
  const Pose* pose = nullptr;
  // Applied above every root: identity for file units, or a normalisation transform.
  Transform root = Transform::Identity();
  std::span<Transform> output;  // one per joint, owned by the caller

  bool validate() const;
  // Returns false, computing nothing, when validate() fails.
  bool run() const;
};

// World positions of the skeleton's end sites from the joints' model transforms.
void end_site_positions(const Skeleton& skeleton, std::span<const Transform> model, std::span<Eigen::Vector3d> output);

}  // namespace marionette
