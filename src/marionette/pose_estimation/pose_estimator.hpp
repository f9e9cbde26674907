#pragma once
// MediaPipe Pose (BlazePose GHUM) on images and video frames: the person detector on the first frame and
// whenever the person is lost, otherwise the crop the previous frame's landmarks give; 33 landmarks in the
// image's pixels with visibility, 33 world landmarks in metres, the presence score. One person, MediaPipe's
// tracking; no smoothing between frames (fitting does that). Models: scripts/fetch_models.sh.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "marionette/capture/landmarks.hpp"
#include "marionette/media/image.hpp"

namespace marionette {
class FrameSource;  // media/frame_source.hpp
}  // namespace marionette

namespace marionette {

enum class PoseModel { lite, full, heavy };
std::string_view pose_model_name(PoseModel model);  // "lite", "full", "heavy": MediaPipe's names
std::optional<PoseModel> parse_pose_model(std::string_view name);

// $MARIONETTE_MODELS/mediapipe-pose-0.5.1675469404, else ~/.cache/marionette/models/mediapipe-pose-0.5.1675469404:
// where scripts/fetch_models.sh puts the models.
std::filesystem::path default_pose_models_dir();

struct PoseEstimatorOptions {
  PoseModel model = PoseModel::full;
  // Inference threads; 0: one for lite and full, two for heavy. Measured on two shared cores (marionette bench
  // capture): lite and full ran faster on one thread, since XNNPACK's pool waits at every operator for a
  // worker that other work keeps off the CPU; heavy's larger operators gain from two (37 -> 21 ms).
  int threads = 0;
  std::filesystem::path models_dir = default_pose_models_dir();
  float min_detection_score = 0.5f;  // MediaPipe's min_detection_confidence
  float min_presence_score = 0.5f;   // MediaPipe's min_tracking_confidence: below it the person is lost
};

class PoseEstimator {
 public:
  // Loads the detector and the landmark model: InputError for a missing or damaged file (a missing one's
  // message says to run scripts/fetch_models.sh).
  static PoseEstimator load(const PoseEstimatorOptions& options = {});
  ~PoseEstimator();
  PoseEstimator(PoseEstimator&&) noexcept;
  PoseEstimator& operator=(PoseEstimator&&) noexcept;

  // The landmarks of the one person in the frame, or nothing where none is found. Frames of one video in
  // order: each after the first starts from the previous one's landmarks.
  std::optional<LandmarkFrame> estimate(const RgbImage& image, double time);
  // Forgets the previous frame: the next estimate runs the detector.
  void reset();

  const PoseEstimatorOptions& options() const;

 private:
  struct Impl;
  explicit PoseEstimator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// One pass of an estimator over a source's frames (the capture command, its benchmark and the app's Capture
// panel): the landmarks, and per frame the milliseconds spent decoding and estimating.
struct LandmarkPass {
  LandmarkSequence landmarks;  // the source's size; its rate, or `fps` where it does not say; the model's name
  std::vector<double> decode_ms, estimate_ms;
};
// The source's frames, at most `max_frames`, through `estimator` from a fresh start (reset() first), in order.
// `progress(frames done)` after each frame; returning false stops there. InputError for a frame that does not
// decode.
LandmarkPass estimate_frames(PoseEstimator& estimator, FrameSource& source, double fps, std::size_t max_frames,
                             const std::function<bool(std::size_t)>& progress = {});

}  // namespace marionette
