// Tracking over opencv-doc's vtest.avi (768 x 576 pedestrians): the whole frame's people are too small for
// MediaPipe's detector (about 90 pixels tall, 26 in its 224-pixel input), so the test crops 200 x 200 pixels
// around the man standing left of the lamp post (at about x 268, feet at y 305) as he starts to walk right.
#include <gtest/gtest.h>

#include <filesystem>

#include "marionette/pose_estimation/pose_estimator.hpp"
#include "support/models.hpp"
#include "video_frames.hpp"

namespace marionette {
namespace {

const std::filesystem::path kVideo = std::filesystem::path(MARIONETTE_OPENCV_DATA) / "vtest.avi";

RgbImage crop(const RgbImage& image, int x0, int y0, int w, int h) {
  RgbImage out{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 3)};
  for (int y = 0; y < h; ++y) std::copy_n(image.at(x0, y0 + y), w * 3, out.at(0, y));
  return out;
}

TEST(PoseEstimatorOnVideo, TracksAPedestrian) {
  MARIONETTE_REQUIRE_MODELS();
  if (!std::filesystem::exists(kVideo)) {
    if (marionette::testing::running_in_ci()) FAIL() << kVideo << " missing (opencv-doc)";
    GTEST_SKIP() << kVideo << " not found (Debian's opencv-doc)";
  }
  const std::vector<RgbImage> frames = marionette::testing::first_video_frames(kVideo.string(), 6);
  ASSERT_EQ(frames.size(), 6u);
  ASSERT_EQ(frames[0].width, 768);
  PoseEstimatorOptions options;
  options.model = PoseModel::lite;
  options.threads = 1;
  options.models_dir = marionette::testing::models_dir();
  PoseEstimator estimator = PoseEstimator::load(options);
  std::optional<Eigen::Vector2f> last_hips;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::optional<LandmarkFrame> frame =
        estimator.estimate(crop(frames[i], 168, 165, 200, 200), 0.1 * static_cast<double>(i));
    ASSERT_TRUE(frame) << "frame " << i;
    const auto at = [&](BodyLandmark b) {
      const ImageLandmark& l = frame->image[static_cast<int>(b)];
      return Eigen::Vector2f(l.x + 168, l.y + 165);  // in the whole frame
    };
    const Eigen::Vector2f hips = (at(BodyLandmark::left_hip) + at(BodyLandmark::right_hip)) / 2;
    const Eigen::Vector2f ankles = (at(BodyLandmark::left_ankle) + at(BodyLandmark::right_ankle)) / 2;
    EXPECT_NEAR(hips.x(), 268 + 8 * static_cast<float>(i), 25) << "frame " << i;  // walking right, about 8 px a frame
    EXPECT_NEAR(hips.y(), 265, 15) << "frame " << i;
    EXPECT_NEAR(ankles.y(), 303, 15) << "frame " << i;
    EXPECT_LT(at(BodyLandmark::nose).y(), at(BodyLandmark::left_shoulder).y());
    EXPECT_LT(at(BodyLandmark::left_shoulder).y(), hips.y());
    if (last_hips) {
      EXPECT_LT((hips - *last_hips).norm(), 20) << "frame " << i << ": the tracked person jumps";
    }
    last_hips = hips;
  }
}

}  // namespace
}  // namespace marionette
