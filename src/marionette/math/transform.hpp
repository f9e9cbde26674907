#pragma once
#include <numbers>

#include <Eigen/Geometry>

namespace marionette {

// Joint-to-parent and joint-to-world frames: a 3x4 affine matrix [R | t].
using Transform = Eigen::AffineCompact3d;

// The one name for pi in Marionette, and degrees (as BVH and the editors give angles) to radians.
inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegreesToRadians = kPi / 180.0;

}  // namespace marionette
