// The crop warp against a hand-made image: an axis-aligned crop copies pixels, half-pixel offsets average
// neighbours, a quarter turn rotates, and the borders are black or the edge's pixels.
#include "marionette/pose_estimation/image_crop.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace marionette::pose {
namespace {

// 4 x 4, red = 10 x + 1, green = 10 y + 1, blue 200.
RgbImage gradient() {
  RgbImage image{4, 4, std::vector<std::uint8_t>(48)};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      image.at(x, y)[0] = static_cast<std::uint8_t>(10 * x + 1);
      image.at(x, y)[1] = static_cast<std::uint8_t>(10 * y + 1);
      image.at(x, y)[2] = 200;
    }
  return image;
}

// The tensor's red and green at (u, v), back in [0, 255].
Eigen::Vector2f rg(const std::vector<float>& t, int width, int u, int v) {
  return {t[(v * width + u) * 3], t[(v * width + u) * 3 + 1]};
}
// Within float rounding (a rotation's sine and cosine).
void expect_near(const Eigen::Vector2f& got, const Eigen::Vector2f& want) {
  EXPECT_NEAR(got.x(), want.x(), 1e-3f);
  EXPECT_NEAR(got.y(), want.y(), 1e-3f);
}

TEST(CropToTensor, AxisAlignedCropCopiesPixels) {
  std::vector<float> t(48);
  crop_to_tensor(gradient(), Roi{{2, 2}, 4, 4, 0}, 4, 4, Border::zero, 0, 255, t);
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 4; ++u) EXPECT_EQ(rg(t, 4, u, v), Eigen::Vector2f(10 * u + 1, 10 * v + 1)) << u << "," << v;
  EXPECT_FLOAT_EQ(t[2], 200.0f);
}

TEST(CropToTensor, RangeMapsBlackAndWhite) {
  std::vector<float> t(48);
  crop_to_tensor(gradient(), Roi{{2, 2}, 4, 4, 0}, 4, 4, Border::zero, -1, 1, t);
  EXPECT_FLOAT_EQ(t[0], -1 + 2 * 1 / 255.0f);
  EXPECT_FLOAT_EQ(t[2], -1 + 2 * 200 / 255.0f);
}

TEST(CropToTensor, HalfPixelOffsetAveragesNeighbours) {
  std::vector<float> t(12);
  crop_to_tensor(gradient(), Roi{{1.5f, 1.5f}, 4, 4, 0}, 2, 2, Border::zero, 0, 255, t);
  // Tensor (1, 1) samples the image at (-0.5 + 2, -0.5 + 2) = (1.5, 1.5).
  EXPECT_EQ(rg(t, 2, 1, 1), Eigen::Vector2f(16, 16));
}

TEST(CropToTensor, QuarterTurn) {
  std::vector<float> t(48);
  crop_to_tensor(gradient(), Roi{{1.5f, 1.5f}, 4, 4, std::numbers::pi_v<float> / 2}, 4, 4, Border::replicate, 0, 255,
                 t);
  // Offsets (u - 2, v - 2) turn to (-(v - 2), u - 2) around (1.5, 1.5): tensor (u, v) reads image
  // (3.5 - v, u - 0.5), beyond the edges the edge pixels.
  expect_near(rg(t, 4, 1, 1), Eigen::Vector2f(26, 6));   // image (2.5, 0.5)
  expect_near(rg(t, 4, 3, 2), Eigen::Vector2f(16, 26));  // image (1.5, 2.5)
  expect_near(rg(t, 4, 0, 0), Eigen::Vector2f(31, 1));   // image (3.5, -0.5): replicated corner
}

TEST(CropToTensor, ZeroBorderIsBlack) {
  std::vector<float> t(48);
  crop_to_tensor(gradient(), Roi{{1.5f, 1.5f}, 16, 16, 0}, 4, 4, Border::zero, 0, 255, t);
  EXPECT_EQ(rg(t, 4, 0, 0), Eigen::Vector2f(0, 0));    // image (-6.5, -6.5)
  EXPECT_EQ(rg(t, 4, 2, 2), Eigen::Vector2f(16, 16));  // image (1.5, 1.5)
  EXPECT_EQ(rg(t, 4, 1, 2), Eigen::Vector2f(0, 0));    // image (-2.5, 1.5): black in every channel
}

TEST(RoiToImage, CornersAndLetterbox) {
  const Roi r = letterbox_roi(640, 480);
  EXPECT_EQ(r.width, 640.0f);
  EXPECT_EQ(roi_to_image(r, {0, 0}), Eigen::Vector2f(0, -80));
  EXPECT_EQ(roi_to_image(r, {1, 1}), Eigen::Vector2f(640, 560));
}

}  // namespace
}  // namespace marionette::pose
