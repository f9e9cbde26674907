// Decoding the landmark model's outputs: tensor pixels through the crop's rectangle back into the image,
// sigmoids, the world landmarks turned by the crop's rotation.
#include "marionette/pose_estimation/pose_landmarker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace marionette::pose {
namespace {

TEST(DecodeLandmarks, ProjectsThroughTheRotatedCrop) {
  std::vector<float> raw(kModelLandmarks * 5, 0.0f), world(kModelLandmarks * 3, 0.0f);
  const float centre[5] = {128, 128, 12.8f, 0, 2};  // the crop's centre; z 0.05 of the crop; logits 0, 2
  const float right[5] = {256, 128, 0, -1, 0};      // the crop's right edge, half way down
  std::copy(std::begin(centre), std::end(centre), raw.begin());
  std::copy(std::begin(right), std::end(right), raw.begin() + 5);
  world[3] = 0.3f, world[4] = 0.1f, world[5] = -0.2f;  // landmark 1
  const Roi roi{{300, 200}, 100, 100, std::numbers::pi_v<float> / 2};
  const LandmarkResult r = decode_landmarks(raw, {}, world, 0.75f, roi);
  EXPECT_EQ(r.presence, 0.75f);
  EXPECT_NEAR(r.image[0].position.x(), 300, 1e-4f);
  EXPECT_NEAR(r.image[0].position.y(), 200, 1e-4f);
  EXPECT_NEAR(r.image[0].position.z(), 5, 1e-5f);  // 0.05 of the crop's 100 pixels
  EXPECT_FLOAT_EQ(r.image[0].visibility, 0.5f);
  EXPECT_FLOAT_EQ(r.image[0].presence, 1.0f / (1.0f + std::exp(-2.0f)));
  // A quarter turn clockwise on the screen: the crop's right edge is below its centre in the image.
  EXPECT_NEAR(r.image[1].position.x(), 300, 1e-4f);
  EXPECT_NEAR(r.image[1].position.y(), 250, 1e-4f);
  EXPECT_FLOAT_EQ(r.image[1].visibility, 1.0f / (1.0f + std::exp(1.0f)));
  EXPECT_NEAR(r.world[1].x(), -0.1f, 1e-6f);
  EXPECT_NEAR(r.world[1].y(), 0.3f, 1e-6f);
  EXPECT_FLOAT_EQ(r.world[1].z(), -0.2f);
}

TEST(RefineFromHeatmap, WeightedMeanAroundTheLandmarkWhereConfident) {
  std::vector<float> landmarks(kModelLandmarks * 5, 0.0f);
  landmarks[0] = 10.5f / 64, landmarks[1] = 20.5f / 64;           // landmark 0 in cell (10, 20)
  landmarks[5] = 40.5f / 64, landmarks[6] = 40.5f / 64;           // landmark 1: no confident cell near it
  landmarks[10] = 1.5f, landmarks[11] = 0.5f;                     // landmark 2 outside: kept
  std::vector<float> heatmap(64 * 64 * kModelLandmarks, -20.0f);  // sigmoid ~0 everywhere
  const auto cell = [&](int row, int column, int landmark) -> float& {
    return heatmap[(static_cast<std::size_t>(row) * 64 + column) * kModelLandmarks + landmark];
  };
  cell(21, 12, 0) = 20.0f;  // confidence ~1, in landmark 0's 7 x 7 window
  cell(22, 13, 0) = 0.0f;   // confidence 0.5
  cell(41, 41, 1) = -1.0f;  // 0.27: below 0.5
  cell(20, 10, 2) = 20.0f;
  std::vector<float> refined = landmarks;
  refine_from_heatmap(refined, heatmap, 64, 64);
  EXPECT_NEAR(refined[0], (12 * 1.0f + 13 * 0.5f) / 1.5f / 64, 1e-4f);
  EXPECT_NEAR(refined[1], (21 * 1.0f + 22 * 0.5f) / 1.5f / 64, 1e-4f);
  EXPECT_EQ(refined[5], landmarks[5]);
  EXPECT_EQ(refined[10], landmarks[10]);
}

TEST(DecodeLandmarks, TrackingRoiFromTheAuxiliaryLandmarks) {
  LandmarkResult r;
  r.image[33].position = {200, 300, 0};  // the hips' midpoint
  r.image[34].position = {200, 220, 0};  // straight above it: upright
  const Roi roi = PoseLandmarker::tracking_roi(r);
  EXPECT_EQ(roi.center, Eigen::Vector2f(200, 300));
  EXPECT_FLOAT_EQ(roi.width, 2 * 80 * 1.25f);
  EXPECT_FLOAT_EQ(roi.rotation, 0.0f);
}

}  // namespace
}  // namespace marionette::pose
