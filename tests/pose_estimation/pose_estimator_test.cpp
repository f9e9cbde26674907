// End to end on opencv-doc's messi5.jpg (548 x 342, a footballer striking the ball, his right arm out to the
// image's left, his left leg stretched to the ball on the right): the detector finds him, and every model
// puts the landmarks on his body, near the points marked by hand below.
#include "marionette/pose_estimation/pose_estimator.hpp"

#include <gtest/gtest.h>
#include <stb_image.h>

#include <filesystem>

#include "marionette/io/input_error.hpp"
#include "marionette/pose_estimation/pose_detector.hpp"
#include "support/models.hpp"

namespace marionette {
namespace {

const std::filesystem::path kMessi = std::filesystem::path(MARIONETTE_OPENCV_DATA) / "messi5.jpg";

RgbImage load_image(const std::filesystem::path& path) {
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load(path.string().c_str(), &w, &h, &channels, 3);
  if (!data) return {};
  RgbImage image{w, h, std::vector<std::uint8_t>(data, data + static_cast<std::size_t>(w) * h * 3)};
  stbi_image_free(data);
  return image;
}

#define REQUIRE_MESSI()                                                                      \
  MARIONETTE_REQUIRE_MODELS();                                                               \
  if (!std::filesystem::exists(kMessi)) {                                                    \
    if (::marionette::testing::running_in_ci()) FAIL() << kMessi << " missing (opencv-doc)"; \
    GTEST_SKIP() << kMessi << " not found (Debian's opencv-doc)";                            \
  }

PoseEstimatorOptions options(PoseModel model) {
  PoseEstimatorOptions o;
  o.model = model;
  o.models_dir = marionette::testing::models_dir();
  o.threads = 1;  // two spin-wait for each other on a loaded machine (bench/pose_estimation measures both)
  return o;
}

TEST(PoseDetector, FindsThePlayer) {
  REQUIRE_MESSI();
  const RgbImage image = load_image(kMessi);
  pose::PoseDetector detector(marionette::testing::model_file("pose_detection.tflite"), 1);
  const std::vector<pose::Detection> people = detector.detect(image, 0.5f);
  ASSERT_EQ(people.size(), 1u);
  const pose::Detection& d = people[0];
  EXPECT_GT(d.score, 0.5f);
  // The box is about his head and shoulders (the head at about 235, 90); keypoint 0 his hips' midpoint
  // (about 275, 235).
  EXPECT_LT(d.xmin, 235);
  EXPECT_GT(d.xmax, 235);
  EXPECT_LT(d.ymin, 90);
  EXPECT_GT(d.ymax, 90);
  EXPECT_LT(d.xmax - d.xmin, 200);
  EXPECT_NEAR(d.keypoints[0].x(), 275, 30);
  EXPECT_NEAR(d.keypoints[0].y(), 235, 30);
  const pose::Roi roi = pose::PoseDetector::roi(d);
  EXPECT_GT(roi.width, 250);  // enough for the whole body
}

// Hand-marked points (pixels): the player's right wrist (image left), left wrist, head, right ankle (the bent
// leg, under him) and left ankle (the leg stretched to the ball).
struct Marked {
  BodyLandmark landmark;
  float x, y;
};
constexpr Marked kMarked[] = {{BodyLandmark::right_wrist, 85, 97},  {BodyLandmark::left_wrist, 362, 162},
                              {BodyLandmark::nose, 240, 95},        {BodyLandmark::right_ankle, 262, 305},
                              {BodyLandmark::left_ankle, 415, 260}, {BodyLandmark::left_hip, 300, 225},
                              {BodyLandmark::right_hip, 245, 235}};

void expect_on_the_player(PoseModel model) {
  REQUIRE_MESSI();
  const RgbImage image = load_image(kMessi);
  PoseEstimator estimator = PoseEstimator::load(options(model));
  const std::optional<LandmarkFrame> frame = estimator.estimate(image, 0.5);
  ASSERT_TRUE(frame) << pose_model_name(model);
  EXPECT_EQ(frame->time, 0.5);
  EXPECT_GT(frame->score, 0.9f);
  for (const Marked& m : kMarked) {
    const ImageLandmark& l = frame->image[static_cast<int>(m.landmark)];
    EXPECT_NEAR(l.x, m.x, 30) << pose_model_name(model) << " " << body_landmark_name(static_cast<int>(m.landmark));
    EXPECT_NEAR(l.y, m.y, 30) << pose_model_name(model) << " " << body_landmark_name(static_cast<int>(m.landmark));
  }
  // Every landmark on the player (his extent, marked: x 65..460, y 60..335), the head above the hips.
  for (const ImageLandmark& l : frame->image) {
    EXPECT_GT(l.x, 45);
    EXPECT_LT(l.x, 480);
    EXPECT_GT(l.y, 40);
    EXPECT_LT(l.y, 355);
  }
  const auto y = [&](BodyLandmark b) { return frame->image[static_cast<int>(b)].y; };
  EXPECT_LT(y(BodyLandmark::nose), y(BodyLandmark::left_shoulder));
  EXPECT_LT(y(BodyLandmark::left_shoulder), y(BodyLandmark::left_hip));
  EXPECT_LT(y(BodyLandmark::right_hip), y(BodyLandmark::right_knee));
  EXPECT_LT(y(BodyLandmark::right_knee), y(BodyLandmark::right_ankle));
  // World landmarks: metres around the hips, the head above them (y down), a body about 1.7 m tall.
  ASSERT_TRUE(frame->world);
  const auto& w = *frame->world;
  const Eigen::Vector3f hips = (w[23] + w[24]) / 2;
  EXPECT_LT(hips.norm(), 0.1f);
  EXPECT_LT(w[0].y(), -0.4f);
  EXPECT_NEAR((w[23] - w[24]).norm(), 0.2f, 0.1f);
  // Tracking: the next frame starts from these landmarks' crop (turned 0.15 rad more than the detector's, a
  // tenth larger) and lands on the same points, within 25 pixels (0.045 of the width: the lite model moves
  // a foot by 18).
  const std::optional<LandmarkFrame> again = estimator.estimate(image, 0.55);
  ASSERT_TRUE(again);
  for (int i = 0; i < kBodyLandmarkCount; ++i) {
    EXPECT_NEAR(again->image[i].x, frame->image[i].x, 25) << i;
    EXPECT_NEAR(again->image[i].y, frame->image[i].y, 25) << i;
  }
}

TEST(PoseEstimator, LiteOnThePlayer) { expect_on_the_player(PoseModel::lite); }
TEST(PoseEstimator, FullOnThePlayer) { expect_on_the_player(PoseModel::full); }
TEST(PoseEstimator, HeavyOnThePlayer) {
  // Reading the 27.7 MB model takes 1.7 s under AddressSanitizer: lite and full stand for it there.
  if (marionette::testing::kAddressSanitizer) GTEST_SKIP() << "too slow under AddressSanitizer";
  expect_on_the_player(PoseModel::heavy);
}

TEST(PoseEstimator, NobodyInAnEmptyImage) {
  MARIONETTE_REQUIRE_MODELS();
  PoseEstimator estimator = PoseEstimator::load(options(PoseModel::lite));
  const RgbImage grey{320, 240, std::vector<std::uint8_t>(320 * 240 * 3, 128)};
  EXPECT_FALSE(estimator.estimate(grey, 0));
  EXPECT_FALSE(estimator.estimate(RgbImage{}, 0));
}

TEST(PoseEstimator, MissingModelsSayHowToGetThem) {
  PoseEstimatorOptions o;
  o.models_dir = "/nonexistent/models";
  try {
    (void)PoseEstimator::load(o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "/nonexistent/models/pose_detection.tflite: model file missing; run scripts/fetch_models.sh to "
                 "fetch MediaPipe Pose's models (or point MARIONETTE_MODELS at a folder that holds them)");
  }
}

TEST(PoseEstimator, ModelNames) {
  EXPECT_EQ(parse_pose_model("heavy"), PoseModel::heavy);
  EXPECT_EQ(parse_pose_model("medium"), std::nullopt);
  EXPECT_EQ(pose_model_name(PoseModel::lite), "lite");
}

}  // namespace
}  // namespace marionette
