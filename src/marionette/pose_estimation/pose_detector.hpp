#pragma once
// MediaPipe Pose's person detector (pose_detection.tflite, 224x224): the image letterboxed into the model's
// input, its 2254 SSD anchors' boxes and keypoints decoded, scores through a sigmoid, weighted non-maximum
// suppression, and the region of interest the landmark model is run on. The options are MediaPipe's
// (mediapipe/modules/pose_detection/pose_detection_cpu.pbtxt, pose_landmark/pose_detection_to_roi.pbtxt).
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <span>
#include <vector>

#include "marionette/media/image.hpp"
#include "marionette/nn/xnnpack_runtime.hpp"
#include "marionette/pose_estimation/image_crop.hpp"

namespace marionette::pose {

// An anchor's centre and size, normalised to the model's input.
struct Anchor {
  float x = 0, y = 0, w = 1, h = 1;
};

// MediaPipe's SsdAnchorsCalculatorOptions, with the pose detector's values.
struct SsdAnchorOptions {
  int input_width = 224, input_height = 224;
  float min_scale = 0.1484375f, max_scale = 0.75f;
  float anchor_offset_x = 0.5f, anchor_offset_y = 0.5f;
  std::vector<int> strides{8, 16, 32, 32, 32};
  std::vector<float> aspect_ratios{1.0f};
  float interpolated_scale_aspect_ratio = 1.0f;  // an extra anchor per position; 0 for none
  bool fixed_anchor_size = true;                 // every anchor 1 x 1
};
std::vector<Anchor> ssd_anchors(const SsdAnchorOptions& options);

// A detected person: a box (the face's, in this model) and 4 keypoints: 0 the hips' midpoint, 1 a point whose
// distance and direction from it give the whole body's size and rotation, 2 the shoulders' midpoint, 3 the
// same for the upper body. Coordinates normalised to the decoding's frame (the model's input, then the image).
struct Detection {
  float score = 0;
  float xmin = 0, ymin = 0, xmax = 0, ymax = 0;
  std::array<Eigen::Vector2f, 4> keypoints{Eigen::Vector2f::Zero(), Eigen::Vector2f::Zero(), Eigen::Vector2f::Zero(),
                                           Eigen::Vector2f::Zero()};
};

// MediaPipe's TensorsToDetectionsCalculator for this model: `boxes` per anchor x centre, y centre, w, h and 4
// keypoints (x, y), in input pixels relative to the anchor; `scores` per anchor, logits clipped to +-100 then a
// sigmoid. Anchors scoring below min_score are dropped.
std::vector<Detection> decode_detections(std::span<const float> boxes, std::span<const float> scores,
                                         const std::vector<Anchor>& anchors, float min_score, float input_size = 224);

// MediaPipe's weighted non-maximum suppression: the best remaining detection and those overlapping it by more
// than `min_iou` merge into their score-weighted mean (box and keypoints), with the best one's score.
std::vector<Detection> weighted_non_max_suppression(std::vector<Detection> detections, float min_iou = 0.3f);

float intersection_over_union(const Detection& a, const Detection& b);

// The logistic function: the models' logits (scores, visibility, presence, heatmaps) to probabilities.
float sigmoid(float x);

// MediaPipe's AlignmentPointsRectsCalculator + RectTransformationCalculator: a square centred on `start`,
// 2 |end - start| wide times `scale`, turned so that start -> end points up. Points in image pixels.
Roi alignment_roi(const Eigen::Vector2f& start, const Eigen::Vector2f& end, float scale);

class PoseDetector {
 public:
  PoseDetector(const std::filesystem::path& model_file, int threads);
  // People in the image, best first; coordinates in the image's pixels.
  std::vector<Detection> detect(const RgbImage& image, float min_score);
  // The landmark model's region of interest for a detection (pixels): keypoints 0 and 1, enlarged 1.25x.
  static Roi roi(const Detection& detection);

 private:
  nn::XnnpackRuntime runtime_;
  std::vector<Anchor> anchors_;
  std::size_t boxes_ = 0, scores_ = 0;  // the outputs' positions in the model
};

}  // namespace marionette::pose
