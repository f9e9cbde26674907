#include "marionette/pose_estimation/pose_landmarker.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "marionette/io/input_error.hpp"
#include "marionette/pose_estimation/model_file.hpp"
#include "marionette/pose_estimation/pose_detector.hpp"

namespace marionette::pose {
namespace {

constexpr int kInputSize = 256;

constexpr int kHeatmapSize = 64;

// The four outputs used, found by name in the model's outputs.
struct Outputs {
  std::size_t landmarks, presence, heatmap, world;
};
Outputs find_outputs(const nn::Model& m) {
  return {find_output(m, "Identity", {1, kModelLandmarks * 5}), find_output(m, "Identity_1", {1, 1}),
          find_output(m, "Identity_3", {1, kHeatmapSize, kHeatmapSize, kModelLandmarks}),
          find_output(m, "Identity_4", {1, kModelLandmarks * 3})};
}

nn::XnnpackRuntime landmark_runtime(const std::filesystem::path& file, int threads) {
  nn::Model model = load_pose_model(file);
  if (model.inputs.size() != 1 || model.tensors[model.inputs[0]].shape != nn::Shape{1, kInputSize, kInputSize, 3})
    throw InputError(fmt::format("{}: expected one input [1, 256, 256, 3] (MediaPipe's pose landmarks)", model.name));
  const Outputs o = find_outputs(model);
  return nn::XnnpackRuntime(std::move(model), threads,
                            {static_cast<int>(o.landmarks), static_cast<int>(o.presence), static_cast<int>(o.heatmap),
                             static_cast<int>(o.world)});
}

}  // namespace

void refine_from_heatmap(std::span<float> landmarks, std::span<const float> heatmap, int height, int width, int kernel,
                         float min_confidence) {
  const int offset = (kernel - 1) / 2;
  for (int i = 0; i < kModelLandmarks; ++i) {
    float* l = &landmarks[static_cast<std::size_t>(i) * 5];
    if (!(l[0] >= 0 && l[0] < 1 && l[1] >= 0 && l[1] < 1)) continue;  // outside the heatmap (or NaN): kept
    const int column = static_cast<int>(l[0] * static_cast<float>(width));
    const int row = static_cast<int>(l[1] * static_cast<float>(height));
    float sum = 0, weighted_column = 0, weighted_row = 0, best = 0;
    for (int r = std::max(0, row - offset); r < std::min(height, row + offset + 1); ++r)
      for (int c = std::max(0, column - offset); c < std::min(width, column + offset + 1); ++c) {
        const float confidence =
            sigmoid(heatmap[(static_cast<std::size_t>(r) * width + c) * kModelLandmarks + static_cast<std::size_t>(i)]);
        sum += confidence;
        best = std::max(best, confidence);
        weighted_column += static_cast<float>(c) * confidence;
        weighted_row += static_cast<float>(r) * confidence;
      }
    if (best >= min_confidence && sum > 0) {
      l[0] = weighted_column / static_cast<float>(width) / sum;  // MediaPipe's: cell corners, not centres
      l[1] = weighted_row / static_cast<float>(height) / sum;
    }
  }
}

LandmarkResult decode_landmarks(std::span<const float> landmarks, std::span<const float> heatmap,
                                std::span<const float> world, float presence, const Roi& roi, int input_size) {
  const float size = static_cast<float>(input_size);
  // x and y normalised to the input (z stays in its pixels), refined, then projected.
  std::vector<float> normalised(landmarks.begin(), landmarks.begin() + kModelLandmarks * 5);
  for (int i = 0; i < kModelLandmarks; ++i) normalised[i * 5] /= size, normalised[i * 5 + 1] /= size;
  if (!heatmap.empty()) refine_from_heatmap(normalised, heatmap, kHeatmapSize, kHeatmapSize);
  LandmarkResult out;
  out.presence = presence;
  const float c = std::cos(roi.rotation), s = std::sin(roi.rotation);
  for (int i = 0; i < kModelLandmarks; ++i) {
    const float* l = &normalised[static_cast<std::size_t>(i) * 5];
    const Eigen::Vector2f p = roi_to_image(roi, Eigen::Vector2f(l[0], l[1]));
    out.image[i].position = {p.x(), p.y(), l[2] / size * roi.width};
    out.image[i].visibility = sigmoid(l[3]);
    out.image[i].presence = sigmoid(l[4]);
    const float* w = &world[static_cast<std::size_t>(i) * 3];
    out.world[i] = {c * w[0] - s * w[1], s * w[0] + c * w[1], w[2]};
  }
  return out;
}

PoseLandmarker::PoseLandmarker(const std::filesystem::path& model_file, int threads)
    : runtime_(landmark_runtime(model_file, threads)) {
  const Outputs o = find_outputs(runtime_.model());
  landmarks_ = o.landmarks, presence_ = o.presence, heatmap_ = o.heatmap, world_ = o.world;
}

LandmarkResult PoseLandmarker::run(const RgbImage& image, const Roi& roi) {
  crop_to_tensor(image, roi, kInputSize, kInputSize, Border::replicate, 0.0f, 1.0f, runtime_.input(0));
  runtime_.run();
  return decode_landmarks(runtime_.output(landmarks_), runtime_.output(heatmap_), runtime_.output(world_),
                          runtime_.output(presence_)[0], roi);
}

Roi PoseLandmarker::tracking_roi(const LandmarkResult& result) {
  return alignment_roi(result.image[33].position.head<2>(), result.image[34].position.head<2>(), 1.25f);
}

}  // namespace marionette::pose
