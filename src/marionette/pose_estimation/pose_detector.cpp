#include "marionette/pose_estimation/pose_detector.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "marionette/io/input_error.hpp"
#include "marionette/pose_estimation/model_file.hpp"

namespace marionette::pose {
namespace {

constexpr int kInputSize = 224;
constexpr int kAnchors = 2254;
constexpr int kValuesPerAnchor = 12;

float anchor_scale(float min_scale, float max_scale, std::size_t index, std::size_t count) {
  if (count == 1) return (min_scale + max_scale) / 2;
  return min_scale + (max_scale - min_scale) * static_cast<float>(index) / static_cast<float>(count - 1);
}

float normalize_radians(float angle) {
  constexpr float two_pi = 2 * std::numbers::pi_v<float>;
  return angle - two_pi * std::floor((angle + std::numbers::pi_v<float>) / two_pi);
}

}  // namespace

float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }

std::vector<Anchor> ssd_anchors(const SsdAnchorOptions& o) {
  std::vector<Anchor> anchors;
  const std::size_t layers = o.strides.size();
  for (std::size_t layer = 0; layer < layers;) {
    // Layers of one stride share the feature map: their anchors interleave at each position.
    std::vector<float> heights, widths;
    std::size_t last = layer;
    for (; last < layers && o.strides[last] == o.strides[layer]; ++last) {
      const float scale = anchor_scale(o.min_scale, o.max_scale, last, layers);
      for (float ratio : o.aspect_ratios) {
        heights.push_back(scale / std::sqrt(ratio));
        widths.push_back(scale * std::sqrt(ratio));
      }
      if (o.interpolated_scale_aspect_ratio > 0) {
        const float next = last + 1 == layers ? 1.0f : anchor_scale(o.min_scale, o.max_scale, last + 1, layers);
        const float interpolated = std::sqrt(scale * next);
        heights.push_back(interpolated / std::sqrt(o.interpolated_scale_aspect_ratio));
        widths.push_back(interpolated * std::sqrt(o.interpolated_scale_aspect_ratio));
      }
    }
    const int stride = o.strides[layer];
    const int rows = (o.input_height + stride - 1) / stride, columns = (o.input_width + stride - 1) / stride;
    for (int y = 0; y < rows; ++y)
      for (int x = 0; x < columns; ++x)
        for (std::size_t a = 0; a < heights.size(); ++a)
          anchors.push_back({(static_cast<float>(x) + o.anchor_offset_x) / static_cast<float>(columns),
                             (static_cast<float>(y) + o.anchor_offset_y) / static_cast<float>(rows),
                             o.fixed_anchor_size ? 1.0f : widths[a], o.fixed_anchor_size ? 1.0f : heights[a]});
    layer = last;
  }
  return anchors;
}

std::vector<Detection> decode_detections(std::span<const float> boxes, std::span<const float> scores,
                                         const std::vector<Anchor>& anchors, float min_score, float input_size) {
  std::vector<Detection> out;
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    const float score = sigmoid(std::clamp(scores[i], -100.0f, 100.0f));
    if (!(score >= min_score)) continue;  // NaN too
    const float* raw = &boxes[i * kValuesPerAnchor];
    const Anchor& a = anchors[i];
    const float cx = raw[0] / input_size * a.w + a.x, cy = raw[1] / input_size * a.h + a.y;
    const float w = raw[2] / input_size * a.w, h = raw[3] / input_size * a.h;
    Detection d;
    d.score = score;
    d.xmin = cx - w / 2, d.ymin = cy - h / 2, d.xmax = cx + w / 2, d.ymax = cy + h / 2;
    for (int k = 0; k < 4; ++k)
      d.keypoints[k] = {raw[4 + 2 * k] / input_size * a.w + a.x, raw[5 + 2 * k] / input_size * a.h + a.y};
    out.push_back(d);
  }
  return out;
}

float intersection_over_union(const Detection& a, const Detection& b) {
  const float iw = std::min(a.xmax, b.xmax) - std::max(a.xmin, b.xmin);
  const float ih = std::min(a.ymax, b.ymax) - std::max(a.ymin, b.ymin);
  if (iw <= 0 || ih <= 0) return 0.0f;
  const float intersection = iw * ih;
  const float united = (a.xmax - a.xmin) * (a.ymax - a.ymin) + (b.xmax - b.xmin) * (b.ymax - b.ymin) - intersection;
  return united > 0 ? intersection / united : 0.0f;
}

std::vector<Detection> weighted_non_max_suppression(std::vector<Detection> remaining, float min_iou) {
  std::stable_sort(remaining.begin(), remaining.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<Detection> out;
  while (!remaining.empty()) {
    const Detection best = remaining.front();
    std::vector<Detection> rest;
    Detection merged = best;
    float total = 0;
    merged.xmin = merged.ymin = merged.xmax = merged.ymax = 0;
    for (auto& k : merged.keypoints) k.setZero();
    for (const Detection& d : remaining) {
      if (intersection_over_union(best, d) <= min_iou) {
        rest.push_back(d);
        continue;
      }
      total += d.score;
      merged.xmin += d.xmin * d.score, merged.ymin += d.ymin * d.score;
      merged.xmax += d.xmax * d.score, merged.ymax += d.ymax * d.score;
      for (int k = 0; k < 4; ++k) merged.keypoints[k] += d.keypoints[k] * d.score;
    }
    if (total > 0) {
      merged.xmin /= total, merged.ymin /= total, merged.xmax /= total, merged.ymax /= total;
      for (auto& k : merged.keypoints) k /= total;
    } else {
      merged = best;  // a degenerate box overlaps nothing, not even itself
      rest.erase(rest.begin());
    }
    out.push_back(merged);
    remaining = std::move(rest);
  }
  return out;
}

Roi alignment_roi(const Eigen::Vector2f& start, const Eigen::Vector2f& end, float scale) {
  const float side = 2 * (end - start).norm() * scale;
  const float rotation =
      normalize_radians(std::numbers::pi_v<float> / 2 - std::atan2(-(end.y() - start.y()), end.x() - start.x()));
  return {start, side, side, rotation};
}

PoseDetector::PoseDetector(const std::filesystem::path& model_file, int threads)
    : runtime_(load_pose_model(model_file), threads), anchors_(ssd_anchors(SsdAnchorOptions{})) {
  const nn::Model& m = runtime_.model();
  if (m.inputs.size() != 1 || m.tensors[m.inputs[0]].shape != nn::Shape{1, kInputSize, kInputSize, 3})
    throw InputError(fmt::format("{}: expected one input [1, 224, 224, 3] (MediaPipe's pose detector)", m.name));
  boxes_ = find_output(m, "Identity", {1, kAnchors, kValuesPerAnchor});
  scores_ = find_output(m, "Identity_1", {1, kAnchors, 1});
}

std::vector<Detection> PoseDetector::detect(const RgbImage& image, float min_score) {
  const Roi letterbox = letterbox_roi(image.width, image.height);
  crop_to_tensor(image, letterbox, kInputSize, kInputSize, Border::zero, -1.0f, 1.0f, runtime_.input(0));
  runtime_.run();
  std::vector<Detection> found = weighted_non_max_suppression(
      decode_detections(runtime_.output(boxes_), runtime_.output(scores_), anchors_, min_score));
  // From the letterboxed square to the image's pixels.
  const auto to_image = [&](const Eigen::Vector2f& uv) { return roi_to_image(letterbox, uv); };
  for (Detection& d : found) {
    const Eigen::Vector2f lo = to_image({d.xmin, d.ymin}), hi = to_image({d.xmax, d.ymax});
    d.xmin = lo.x(), d.ymin = lo.y(), d.xmax = hi.x(), d.ymax = hi.y();
    for (auto& k : d.keypoints) k = to_image(k);
  }
  return found;
}

Roi PoseDetector::roi(const Detection& detection) {
  return alignment_roi(detection.keypoints[0], detection.keypoints[1], 1.25f);
}

}  // namespace marionette::pose
