#pragma once
// MediaPipe Pose's landmark model (pose_landmark_lite|full|heavy.tflite, 256x256): the region of interest
// cropped (rotated, bilinear, edges replicated, RGB in [0, 1]), the model run for its landmarks, presence score
// heatmap and world landmarks (its segmentation mask is not computed), and the 39 landmarks decoded,
// refined by the heatmap and projected back into the image (MediaPipe's TensorsToLandmarks,
// RefineLandmarksFromHeatmap, LandmarkProjection, WorldLandmarkProjection).
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <span>

#include "marionette/media/image.hpp"
#include "marionette/nn/xnnpack_runtime.hpp"
#include "marionette/pose_estimation/image_crop.hpp"

namespace marionette::pose {

// The model's 33 body landmarks and 2 auxiliary ones (33: the hips' midpoint, 34: a point giving the body's
// size and rotation, for the next frame's crop), then 4 more it uses internally.
inline constexpr int kModelLandmarks = 39;

struct RawLandmark {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // image pixels; z relative to the hips, in pixels
  float visibility = 0, presence = 0;                  // after their sigmoids
};

struct LandmarkResult {
  float presence = 0;  // the person's presence score
  std::array<RawLandmark, kModelLandmarks> image{};
  std::array<Eigen::Vector3f, kModelLandmarks> world{};  // metres, hips at the origin, the crop's rotation undone
};

// The heatmap's refinement (MediaPipe's RefineLandmarksFromHeatmapCalculator, kernel 7): each landmark's x
// and y (normalised to the model's input) become the sigmoid-weighted mean position of the heatmap's 7 x 7
// cells around it, where the most confident of them reaches `min_confidence`. `heatmap` is H x W x 39.
void refine_from_heatmap(std::span<float> landmarks, std::span<const float> heatmap, int height, int width,
                         int kernel = 7, float min_confidence = 0.5f);

// Decodes the model's outputs: `landmarks` 39 x (x, y, z, visibility, presence) in the 256x256 input's pixels,
// refined by `heatmap` (64 x 64 x 39; none where empty), `world` 39 x (x, y, z), for a crop taken at `roi`.
LandmarkResult decode_landmarks(std::span<const float> landmarks, std::span<const float> heatmap,
                                std::span<const float> world, float presence, const Roi& roi, int input_size = 256);

class PoseLandmarker {
 public:
  PoseLandmarker(const std::filesystem::path& model_file, int threads);
  LandmarkResult run(const RgbImage& image, const Roi& roi);
  // The next frame's region of interest from this one's auxiliary landmarks 33 and 34, enlarged 1.25x as the
  // detector's (MediaPipe's pose_landmarks_to_roi; a later version of that graph says 1.5x, which makes this
  // model's crop grow by a third at every frame: 420, 553, 650 pixels on messi5.jpg).
  static Roi tracking_roi(const LandmarkResult& result);

 private:
  nn::XnnpackRuntime runtime_;
  std::size_t landmarks_ = 0, presence_ = 0, heatmap_ = 0, world_ = 0;  // the outputs' positions in the model
};

}  // namespace marionette::pose
