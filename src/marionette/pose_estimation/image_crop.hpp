#pragma once
// Model inputs cut from an image: a rotated rectangle of the image sampled by an affine warp with bilinear
// filtering into a float tensor (NHWC, RGB), as MediaPipe's ImageToTensorCalculator does on the CPU (OpenCV's
// warp: the tensor's corners on the rectangle's corners, pixel centres at whole coordinates).
#include <Eigen/Core>
#include <span>

#include "marionette/media/image.hpp"

namespace marionette::pose {

// A rectangle in the image, in pixels; `rotation` in radians turns its axes clockwise on the screen (x right,
// y down), MediaPipe's convention.
struct Roi {
  Eigen::Vector2f center = Eigen::Vector2f::Zero();
  float width = 0, height = 0;
  float rotation = 0;
};

// The image point that the rectangle's normalised point (u, v) lands on ((0, 0) its top left, (1, 1) its
// bottom right, before rotation).
Eigen::Vector2f roi_to_image(const Roi& roi, const Eigen::Vector2f& uv);

// The whole image centred in a square of its longer side: the detector's letterboxed input.
Roi letterbox_roi(int width, int height);

enum class Border { zero, replicate };

// Samples `roi` into `out` (width * height * 3 floats), pixel values mapped from [0, 255] onto [lo, hi].
// Outside the image: black (zero) or the nearest edge pixel (replicate).
void crop_to_tensor(const RgbImage& image, const Roi& roi, int width, int height, Border border, float lo, float hi,
                    std::span<float> out);

}  // namespace marionette::pose
