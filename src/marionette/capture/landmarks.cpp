#include "marionette/capture/landmarks.hpp"

namespace marionette {

std::string_view body_landmark_name(int landmark) {
  static constexpr std::array<std::string_view, kBodyLandmarkCount> names = {
      "nose",        "left_eye_inner",  "left_eye",        "left_eye_outer", "right_eye_inner",
      "right_eye",   "right_eye_outer", "left_ear",        "right_ear",      "mouth_left",
      "mouth_right", "left_shoulder",   "right_shoulder",  "left_elbow",     "right_elbow",
      "left_wrist",  "right_wrist",     "left_pinky",      "right_pinky",    "left_index",
      "right_index", "left_thumb",      "right_thumb",     "left_hip",       "right_hip",
      "left_knee",   "right_knee",      "left_ankle",      "right_ankle",    "left_heel",
      "right_heel",  "left_foot_index", "right_foot_index"};
  if (landmark < 0 || landmark >= kBodyLandmarkCount) return {};
  return names[static_cast<std::size_t>(landmark)];
}

BodyLandmark other_side(BodyLandmark landmark) {
  // MediaPipe's order: the nose, the left eye's three and the right eye's three, then left-right pairs.
  const int i = static_cast<int>(landmark);
  if (i == 0) return landmark;
  if (i <= 6) return static_cast<BodyLandmark>(i <= 3 ? i + 3 : i - 3);
  return static_cast<BodyLandmark>(i % 2 == 1 ? i + 1 : i - 1);
}

}  // namespace marionette
