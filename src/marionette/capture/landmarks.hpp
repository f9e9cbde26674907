#pragma once
// Body landmarks, the common currency of markerless capture: what the pose estimator (pose_estimation/) and
// the keypoint readers (io/keypoints_file) produce, and what fitting onto a skeleton (capture/) consumes.
// Always MediaPipe Pose's 33 landmarks in its order; other estimators' keypoints (COCO-17, OpenPose BODY_25)
// are mapped onto them, the landmarks they lack marked with visibility 0.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

// MediaPipe's order; left and right are the person's own.
enum class BodyLandmark : int {
  nose,
  left_eye_inner,
  left_eye,
  left_eye_outer,
  right_eye_inner,
  right_eye,
  right_eye_outer,
  left_ear,
  right_ear,
  mouth_left,
  mouth_right,
  left_shoulder,
  right_shoulder,
  left_elbow,
  right_elbow,
  left_wrist,
  right_wrist,
  left_pinky,
  right_pinky,
  left_index,
  right_index,
  left_thumb,
  right_thumb,
  left_hip,
  right_hip,
  left_knee,
  right_knee,
  left_ankle,
  right_ankle,
  left_heel,
  right_heel,
  left_foot_index,
  right_foot_index,
};
inline constexpr int kBodyLandmarkCount = 33;

// "left_shoulder" and so on; empty for an index out of range.
std::string_view body_landmark_name(int landmark);
// The same landmark on the person's other side (left_eye_inner: right_eye_inner); the nose is its own.
BodyLandmark other_side(BodyLandmark landmark);

struct ImageLandmark {
  float x = 0, y = 0;    // pixels of the input image, x right, y down
  float z = 0;           // depth relative to the hips, in the same units as x (MediaPipe's convention)
  float visibility = 0;  // 0..1: how likely the point is visible and inside the image; 0 where unknown
};

struct LandmarkFrame {
  double time = 0;  // seconds from the start of the input
  float score = 0;  // the person's presence score, 0..1
  std::array<ImageLandmark, kBodyLandmarkCount> image{};
  // Metres, origin halfway between the hips, MediaPipe's axes (x right, y down, z away from the camera).
  // Absent for 2D-only keypoints (COCO-17, OpenPose).
  std::optional<std::array<Eigen::Vector3f, kBodyLandmarkCount>> world;
};

// One input's landmarks, a frame per input frame; std::nullopt where no person was found.
struct LandmarkSequence {
  int width = 0, height = 0;  // the input's size in pixels
  double fps = 0;
  std::string model;  // "lite", "full", "heavy", or the estimator the keypoints came from ("coco", "openpose")
  std::vector<std::optional<LandmarkFrame>> frames;
};

}  // namespace marionette
