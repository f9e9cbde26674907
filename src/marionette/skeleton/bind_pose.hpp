#pragma once
// The rest pose as a bind pose, for skins whose files give no inverse bind matrices (the course format,
// joints that no bone of an FBX or COLLADA mesh binds).
#include <vector>

#include "marionette/math/transform.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

// B_i^-1 for every joint, with B_i the joint-to-model transform of rest_pose(skeleton) (for BVH: every
// channel zero, each joint at its OFFSET), exactly as forward kinematics gives it: no normalisation.
std::vector<Transform> rest_pose_inverse_binds(const Skeleton& skeleton);

}  // namespace marionette
