#include "marionette/pose_estimation/image_crop.hpp"

#include <algorithm>
#include <cmath>

namespace marionette::pose {

Eigen::Vector2f roi_to_image(const Roi& roi, const Eigen::Vector2f& uv) {
  const float x = (uv.x() - 0.5f) * roi.width, y = (uv.y() - 0.5f) * roi.height;
  const float c = std::cos(roi.rotation), s = std::sin(roi.rotation);
  return roi.center + Eigen::Vector2f(c * x - s * y, s * x + c * y);
}

Roi letterbox_roi(int width, int height) {
  const float side = static_cast<float>(std::max(width, height));
  return {Eigen::Vector2f(static_cast<float>(width) / 2, static_cast<float>(height) / 2), side, side, 0.0f};
}

void crop_to_tensor(const RgbImage& image, const Roi& roi, int width, int height, Border border, float lo, float hi,
                    std::span<float> out) {
  const float scale = (hi - lo) / 255.0f;
  const int w = image.width, h = image.height;
  // One pixel's channels, or black / the clamped edge outside the image.
  const auto pixel = [&](int x, int y, int c) -> float {
    if (x < 0 || y < 0 || x >= w || y >= h) {
      if (border == Border::zero || w == 0 || h == 0) return 0.0f;
      x = std::clamp(x, 0, w - 1), y = std::clamp(y, 0, h - 1);
    }
    return image.at(x, y)[c];
  };
  const Eigen::Vector2f origin = roi_to_image(roi, Eigen::Vector2f::Zero());
  const Eigen::Vector2f step_x = (roi_to_image(roi, Eigen::Vector2f(1, 0)) - origin) / static_cast<float>(width);
  const Eigen::Vector2f step_y = (roi_to_image(roi, Eigen::Vector2f(0, 1)) - origin) / static_cast<float>(height);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      Eigen::Vector2f p = origin + step_x * static_cast<float>(u) + step_y * static_cast<float>(v);
      // Far outside (or NaN from a degenerate rectangle): a point just off the image, so the casts stay defined.
      for (int i = 0; i < 2; ++i) p[i] = std::abs(p[i]) < 1e6f ? p[i] : -2.0f;
      const float fx = std::floor(p.x()), fy = std::floor(p.y());
      const float ax = p.x() - fx, ay = p.y() - fy;
      const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
      float* dst = &out[(static_cast<std::size_t>(v) * width + u) * 3];
      for (int c = 0; c < 3; ++c) {
        const float value = (pixel(x0, y0, c) * (1 - ax) + pixel(x0 + 1, y0, c) * ax) * (1 - ay) +
                            (pixel(x0, y0 + 1, c) * (1 - ax) + pixel(x0 + 1, y0 + 1, c) * ax) * ay;
        dst[c] = lo + value * scale;
      }
    }
}

}  // namespace marionette::pose
