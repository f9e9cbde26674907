#pragma once
// Body keypoints from files, as MediaPipe's 33 landmarks (capture/landmarks.hpp):
// - COCO-17, the results format of Detectron2 and MMPose's COCO metric: a list of
//   {"image_id": N, "category_id": 1, "keypoints": [x, y, score] x 17, "score": S}, several per image; and
//   MMPose's demo predictions, {"instance_info": [{"frame_id": N, "instances": [{"keypoints": [[x, y] x 17],
//   "keypoint_scores": [17], "bbox_score": S}, ...]}, ...]} (or, for one image, the instances themselves).
//   Frame k is image (frame) id first + k, `first` the smallest id; an id between with nobody is a missing
//   frame. A person's keypoint score becomes the landmark's visibility, clamped to [0, 1] (Detectron2's are
//   heatmap logits); the person with the highest score is kept.
// - OpenPose BODY_25: one {"version": V, "people": [{"pose_keypoints_2d": [x, y, c] x 25, ...}, ...]} per
//   frame, a folder of *_keypoints.json (sorted by name) or one such file. The person with the highest sum of
//   confidences is kept; confidence 0 is a missing keypoint, a frame with nobody a missing frame. The frame's
//   score is the mean confidence.
// - Our own landmarks file (read and written):
//   {"width": W, "height": H, "fps": F, "model": "full", "frames": [{"t": seconds, "score": p,
//    "image": [[x, y, z, visibility] x 33], "world": [[x, y, z] x 33]} or null, ...]}, "world" absent for
//   2D-only frames. Written numbers are the shortest decimals that read back to the same float (double for
//   t and fps), so a round trip is exact.
// COCO and OpenPose carry no world landmarks, image size or frame rate: those come from KeypointsOptions.
// Every error is an InputError "FILE:LINE:COL: expected X, found Y" at the value at fault.
#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "marionette/capture/landmarks.hpp"

namespace marionette {

enum class KeypointsFormat { coco, openpose, mediapipe };

// "coco", "openpose", "mediapipe" (--format); nullopt for anything else.
std::optional<KeypointsFormat> parse_keypoints_format(std::string_view name);
std::string_view keypoints_format_name(KeypointsFormat format);

// What a file may hold: frames (ids spanned, for COCO), people per image or frame, the image's side in
// pixels, the frame rate, and bytes per file.
inline constexpr std::size_t kMaxKeypointFrames = 100'000;
inline constexpr std::size_t kMaxKeypointPeople = 1'000;
inline constexpr int kMaxKeypointImageSide = 1 << 16;
inline constexpr double kMaxKeypointFps = 1000.0;
inline constexpr std::size_t kMaxKeypointFileBytes = std::size_t{1} << 30;

// Which landmark each estimator's keypoint is, in their orders; nullopt for those MediaPipe lacks (BODY_25's
// neck, mid-hip and small toes).
inline constexpr std::array<BodyLandmark, 17> kCocoKeypointLandmarks = {
    BodyLandmark::nose,        BodyLandmark::left_eye,      BodyLandmark::right_eye,      BodyLandmark::left_ear,
    BodyLandmark::right_ear,   BodyLandmark::left_shoulder, BodyLandmark::right_shoulder, BodyLandmark::left_elbow,
    BodyLandmark::right_elbow, BodyLandmark::left_wrist,    BodyLandmark::right_wrist,    BodyLandmark::left_hip,
    BodyLandmark::right_hip,   BodyLandmark::left_knee,     BodyLandmark::right_knee,     BodyLandmark::left_ankle,
    BodyLandmark::right_ankle};
inline constexpr std::array<std::optional<BodyLandmark>, 25> kBody25KeypointLandmarks = {BodyLandmark::nose,
                                                                                         std::nullopt,
                                                                                         BodyLandmark::right_shoulder,
                                                                                         BodyLandmark::right_elbow,
                                                                                         BodyLandmark::right_wrist,
                                                                                         BodyLandmark::left_shoulder,
                                                                                         BodyLandmark::left_elbow,
                                                                                         BodyLandmark::left_wrist,
                                                                                         std::nullopt,
                                                                                         BodyLandmark::right_hip,
                                                                                         BodyLandmark::right_knee,
                                                                                         BodyLandmark::right_ankle,
                                                                                         BodyLandmark::left_hip,
                                                                                         BodyLandmark::left_knee,
                                                                                         BodyLandmark::left_ankle,
                                                                                         BodyLandmark::right_eye,
                                                                                         BodyLandmark::left_eye,
                                                                                         BodyLandmark::right_ear,
                                                                                         BodyLandmark::left_ear,
                                                                                         BodyLandmark::left_foot_index,
                                                                                         std::nullopt,
                                                                                         BodyLandmark::left_heel,
                                                                                         BodyLandmark::right_foot_index,
                                                                                         std::nullopt,
                                                                                         BodyLandmark::right_heel};

struct KeypointsOptions {
  std::optional<KeypointsFormat> format;  // nullopt: guessed from the content (a folder is OpenPose)
  // For COCO and OpenPose, which do not say: the input's size (0: unknown) and frame rate (frame k at k / fps).
  int width = 0, height = 0;
  double fps = 30.0;
};

// The format the text holds: a list (or an object with "instance_info") is COCO, an object with "people"
// OpenPose, one with "frames" ours. InputError for JSON that is none of them.
KeypointsFormat guess_keypoints_format(std::string_view text, std::string_view file);

// One file's text in the given (or guessed) format; a single OpenPose frame gives a sequence of one.
// std::invalid_argument for options outside the limits above (a caller's bug, not the file's).
LandmarkSequence parse_keypoints(std::string_view text, std::string_view file, const KeypointsOptions& options = {});
// A file, or a folder of OpenPose frames.
LandmarkSequence read_keypoints(const std::filesystem::path& path, const KeypointsOptions& options = {});

// Our landmarks file. std::invalid_argument for a sequence that the reader would refuse (a number that is not
// finite, a visibility or score outside [0, 1], times that go back, sizes outside the limits).
std::string format_landmarks(const LandmarkSequence& sequence);
void write_landmarks(const std::filesystem::path& path, const LandmarkSequence& sequence);  // atomic

}  // namespace marionette
