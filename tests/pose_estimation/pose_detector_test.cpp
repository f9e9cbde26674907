// The detector's post-processing on synthetic tensors: MediaPipe's anchors, box and keypoint decoding, weighted
// non-maximum suppression, the region of interest.
#include "marionette/pose_estimation/pose_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace marionette::pose {
namespace {

TEST(SsdAnchors, MediaPipePoseDetectorLayout) {
  const std::vector<Anchor> anchors = ssd_anchors(SsdAnchorOptions{});
  ASSERT_EQ(anchors.size(), 2254u);  // 28x28x2 + 14x14x2 + 7x7x6
  // Stride 8: 2 anchors at each of 28 x 28 positions, row by row.
  EXPECT_FLOAT_EQ(anchors[0].x, 0.5f / 28);
  EXPECT_FLOAT_EQ(anchors[1].x, 0.5f / 28);
  EXPECT_FLOAT_EQ(anchors[2].x, 1.5f / 28);
  EXPECT_FLOAT_EQ(anchors[56].y, 1.5f / 28);
  // Stride 16 from 1568; the three stride-32 layers share one 7 x 7 map, 6 anchors a position, from 1960.
  EXPECT_FLOAT_EQ(anchors[1568].x, 0.5f / 14);
  EXPECT_FLOAT_EQ(anchors[1960].x, 0.5f / 7);
  EXPECT_FLOAT_EQ(anchors[1965].x, 0.5f / 7);
  EXPECT_FLOAT_EQ(anchors[1966].x, 1.5f / 7);
  EXPECT_FLOAT_EQ(anchors[2253].x, 6.5f / 7);
  EXPECT_FLOAT_EQ(anchors[2253].y, 6.5f / 7);
  for (const Anchor& a : anchors) {  // fixed_anchor_size
    EXPECT_EQ(a.w, 1.0f);
    EXPECT_EQ(a.h, 1.0f);
  }
}

TEST(SsdAnchors, SizesWhereNotFixed) {
  SsdAnchorOptions o;
  o.fixed_anchor_size = false;
  o.strides = {8, 16};
  o.min_scale = 0.2f, o.max_scale = 0.6f;
  const std::vector<Anchor> a = ssd_anchors(o);
  EXPECT_FLOAT_EQ(a[0].w, 0.2f);                    // layer 0's scale
  EXPECT_FLOAT_EQ(a[1].w, std::sqrt(0.2f * 0.6f));  // interpolated with the next layer's
  EXPECT_FLOAT_EQ(a[28 * 28 * 2].w, 0.6f);
  EXPECT_FLOAT_EQ(a[28 * 28 * 2 + 1].w, std::sqrt(0.6f));  // the last layer interpolates with 1
}

TEST(DecodeDetections, BoxesAndKeypointsRelativeToTheirAnchor) {
  const std::vector<Anchor> anchors = ssd_anchors(SsdAnchorOptions{});
  std::vector<float> boxes(anchors.size() * 12, 0.0f), scores(anchors.size(), -5.0f);
  const std::size_t k = 1000;
  scores[k] = 2.0f;
  const float raw[12] = {22.4f, -11.2f, 44.8f, 67.2f, 0, 0, 11.2f, 22.4f, -22.4f, 0, 0, 0};
  std::copy(std::begin(raw), std::end(raw), boxes.begin() + k * 12);
  const std::vector<Detection> found = decode_detections(boxes, scores, anchors, 0.5f);
  ASSERT_EQ(found.size(), 1u);
  const Detection& d = found[0];
  EXPECT_FLOAT_EQ(d.score, 1.0f / (1.0f + std::exp(-2.0f)));
  const float cx = anchors[k].x + 0.1f, cy = anchors[k].y - 0.05f;
  EXPECT_NEAR(d.xmin, cx - 0.1f, 1e-6f);
  EXPECT_NEAR(d.xmax, cx + 0.1f, 1e-6f);
  EXPECT_NEAR(d.ymin, cy - 0.15f, 1e-6f);
  EXPECT_NEAR(d.ymax, cy + 0.15f, 1e-6f);
  EXPECT_NEAR(d.keypoints[0].x(), anchors[k].x, 1e-6f);
  EXPECT_NEAR(d.keypoints[1].x(), anchors[k].x + 0.05f, 1e-6f);
  EXPECT_NEAR(d.keypoints[1].y(), anchors[k].y + 0.1f, 1e-6f);
  EXPECT_NEAR(d.keypoints[2].x(), anchors[k].x - 0.1f, 1e-6f);
}

Detection box(float x0, float y0, float x1, float y1, float score, float keypoint_x) {
  Detection d;
  d.xmin = x0, d.ymin = y0, d.xmax = x1, d.ymax = y1, d.score = score;
  for (auto& k : d.keypoints) k = {keypoint_x, 0.5f};
  return d;
}

TEST(WeightedNms, MergesOverlapsByScoreAndKeepsTheRest) {
  const std::vector<Detection> out =
      weighted_non_max_suppression({box(0.1f, 0.1f, 0.5f, 0.5f, 0.6f, 0.2f), box(0.7f, 0.7f, 0.9f, 0.9f, 0.7f, 0.8f),
                                    box(0.12f, 0.1f, 0.52f, 0.5f, 0.9f, 0.3f)});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FLOAT_EQ(out[0].score, 0.9f);  // the best one's score
  EXPECT_NEAR(out[0].xmin, (0.12f * 0.9f + 0.1f * 0.6f) / 1.5f, 1e-6f);
  EXPECT_NEAR(out[0].xmax, (0.52f * 0.9f + 0.5f * 0.6f) / 1.5f, 1e-6f);
  EXPECT_NEAR(out[0].keypoints[3].x(), (0.3f * 0.9f + 0.2f * 0.6f) / 1.5f, 1e-6f);
  EXPECT_FLOAT_EQ(out[1].score, 0.7f);
  EXPECT_FLOAT_EQ(out[1].xmin, 0.7f);
}

TEST(WeightedNms, OverlapAtTheThresholdStaysApart) {
  // IoU of these two: 1/3, above 0.3; with a threshold of 0.34 they stay two.
  const Detection a = box(0, 0, 2, 1, 0.9f, 0), b = box(1, 0, 3, 1, 0.8f, 0);
  EXPECT_FLOAT_EQ(intersection_over_union(a, b), 1.0f / 3);
  EXPECT_EQ(weighted_non_max_suppression({a, b}, 0.3f).size(), 1u);
  EXPECT_EQ(weighted_non_max_suppression({a, b}, 0.34f).size(), 2u);
}

TEST(AlignmentRoi, UprightAndTurned) {
  // The body's size point straight above the hips: no rotation.
  const Roi up = alignment_roi({100, 200}, {100, 150}, 1.25f);
  EXPECT_FLOAT_EQ(up.rotation, 0.0f);
  EXPECT_FLOAT_EQ(up.width, 125.0f);
  EXPECT_FLOAT_EQ(up.height, 125.0f);
  EXPECT_EQ(up.center, Eigen::Vector2f(100, 200));
  // To the right of the hips: the body lies along +x, a quarter turn.
  EXPECT_NEAR(alignment_roi({100, 200}, {150, 200}, 1.0f).rotation, std::numbers::pi_v<float> / 2, 1e-6f);
  EXPECT_NEAR(alignment_roi({100, 200}, {50, 200}, 1.0f).rotation, -std::numbers::pi_v<float> / 2, 1e-6f);
  EXPECT_NEAR(std::abs(alignment_roi({100, 200}, {100, 250}, 1.0f).rotation), std::numbers::pi_v<float>, 1e-6f);
}

}  // namespace
}  // namespace marionette::pose
