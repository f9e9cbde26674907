#pragma once
// The built-in character's skin, made in code: a smooth closed surface around the rest pose (the smooth union
// of tapered capsules along the bones, extracted with surface nets and projected onto the exact isosurface),
// with weights from the distance to each bone, smoothed over the surface.
#include <vector>

#include <Eigen/Core>

#include "marionette/skeleton/skeleton.hpp"
#include "marionette/skinning/skinned_mesh.hpp"

namespace marionette {

// A bone's flesh: a capsule from `from` to `to` (fractions along the segment joint -> child), radius
// tapering from r0 to r1, owned by `joint` for skinning.
struct FleshSegment {
  int joint = 0;
  Eigen::Vector3d a, b;
  double r0 = 1.0, r1 = 1.0;
};

// The flesh of the built-in humanoid (joint names as in builtin.cpp), in rest-pose model space.
std::vector<FleshSegment> builtin_flesh(const Skeleton& skeleton);

// The skin around the segments at grid spacing `cell` (model units): closed, counter-clockwise from outside,
// exact normals of the implicit surface, 4 influences per vertex, bound in the skeleton's rest pose.
SkinnedMesh build_skin(const Skeleton& skeleton, const std::vector<FleshSegment>& flesh, double cell);

}  // namespace marionette
