// Inference per frame on messi5.jpg (548 x 342): the person detector (letterbox, model, decoding, NMS), each
// landmark model on the detector's crop (crop, model, decoding), and a tracked frame (PoseEstimator::estimate
// on the previous frame's crop), on 1 and 2 threads. XNNPACK picks its kernels for the CPU itself; the
// context names the CPU and its best SIMD target.
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>
#include <stb_image.h>

#include "marionette/platform/simd_target.hpp"
#include "marionette/pose_estimation/pose_detector.hpp"
#include "marionette/pose_estimation/pose_estimator.hpp"
#include "marionette/pose_estimation/pose_landmarker.hpp"

namespace marionette {
namespace {

const RgbImage& messi() {
  static const RgbImage image = [] {
    int w = 0, h = 0, channels = 0;
    stbi_uc* data = stbi_load("/usr/share/doc/opencv-doc/examples/data/messi5.jpg", &w, &h, &channels, 3);
    RgbImage out;
    if (data) out = {w, h, std::vector<std::uint8_t>(data, data + static_cast<std::size_t>(w) * h * 3)};
    stbi_image_free(data);
    return out;
  }();
  return image;
}

std::filesystem::path model(const std::string& name) { return default_pose_models_dir() / name; }

bool ready(benchmark::State& state) {
  if (messi().width == 0)
    state.SkipWithError("messi5.jpg missing (Debian's opencv-doc)");
  else if (!std::filesystem::exists(model("pose_detection.tflite")))
    state.SkipWithError("models missing: run scripts/fetch_models.sh");
  else
    return true;
  return false;
}

void Detector(benchmark::State& state) {
  if (!ready(state)) return;
  pose::PoseDetector detector(model("pose_detection.tflite"), static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(detector.detect(messi(), 0.5f));
}
BENCHMARK(Detector)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void Landmarks(benchmark::State& state, const char* name) {
  if (!ready(state)) return;
  const int threads = static_cast<int>(state.range(0));
  pose::PoseDetector detector(model("pose_detection.tflite"), threads);
  const pose::Roi roi = pose::PoseDetector::roi(detector.detect(messi(), 0.5f).at(0));
  pose::PoseLandmarker landmarker(model(std::string("pose_landmark_") + name + ".tflite"), threads);
  for (auto _ : state) benchmark::DoNotOptimize(landmarker.run(messi(), roi));
}
BENCHMARK_CAPTURE(Landmarks, lite, "lite")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Landmarks, full, "full")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Landmarks, heavy, "heavy")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void Tracked(benchmark::State& state, PoseModel which) {
  if (!ready(state)) return;
  PoseEstimatorOptions options;
  options.model = which;
  options.threads = static_cast<int>(state.range(0));
  PoseEstimator estimator = PoseEstimator::load(options);
  estimator.estimate(messi(), 0);  // the detector's frame; the ones timed track
  double time = 0;
  for (auto _ : state) benchmark::DoNotOptimize(estimator.estimate(messi(), time += 1.0 / 30));
}
BENCHMARK_CAPTURE(Tracked, lite, PoseModel::lite)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Tracked, full, PoseModel::full)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(Tracked, heavy, PoseModel::heavy)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

const bool kContext = [] {
  benchmark::AddCustomContext("cpu", cpu_model());
  benchmark::AddCustomContext("simd_target", std::string(simd_target_name(best_supported())));
  return true;
}();

}  // namespace
}  // namespace marionette
