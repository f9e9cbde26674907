#pragma once
#include <Eigen/Geometry>

namespace marionette {

// Joint-to-parent and joint-to-world frames: a 3x4 affine matrix [R | t].
using Transform = Eigen::AffineCompact3d;

constexpr double kDegreesToRadians = 3.14159265358979323846 / 180.0;

}  // namespace marionette
