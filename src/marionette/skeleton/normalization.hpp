#pragma once
// The optional object-to-world normalisation of the course reference: a uniform power-of-ten scale that puts
// the longest side of the bounding box in [1, 10), centred on x and z, lowest point at y = 0.
#include <span>

#include <Eigen/Geometry>

#include "marionette/math/transform.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

// Bounds of every joint and end site of one posed skeleton.
Eigen::AlignedBox3d skeleton_bounds(const Skeleton& skeleton, std::span<const Transform> model);

Transform normalization_transform(const Eigen::AlignedBox3d& bounds);

}  // namespace marionette
