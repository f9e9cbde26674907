// MediaPipe Pose's four models read and run on XNNPACK, against the whole-model reference run on the same
// random input. Under AddressSanitizer the reference runs of the two larger landmark models are left out
// (tens of seconds there); the detector and the lite model stand for them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "marionette/nn/reference.hpp"
#include "marionette/nn/tflite_reader.hpp"
#include "marionette/nn/xnnpack_runtime.hpp"
#include "support/models.hpp"

namespace marionette::nn {
namespace {

// Outputs' largest difference relative to their largest magnitude (at least 1).
void expect_close(const std::string& file, float tolerance) {
  MARIONETTE_REQUIRE_MODELS();
  const Model model = load_tflite(marionette::testing::model_file(file));
  ReferenceInterpreter reference(model);
  XnnpackRuntime xnnpack(model, 1);  // one thread: two spin-wait for each other on a loaded machine
  std::mt19937 random(7);
  auto in = reference.input(0);
  for (float& v : in) v = std::uniform_real_distribution<float>(0.0f, 1.0f)(random);
  std::copy(in.begin(), in.end(), xnnpack.input(0).begin());
  reference.run();
  xnnpack.run();
  for (std::size_t o = 0; o < model.outputs.size(); ++o) {
    const auto want = reference.output(o), got = xnnpack.output(o);
    float scale = 1.0f, worst = 0.0f;
    for (std::size_t i = 0; i < want.size(); ++i) {
      scale = std::max(scale, std::abs(want[i]));
      worst = std::max(worst, std::abs(want[i] - got[i]));
    }
    EXPECT_LE(worst, tolerance * scale) << file << " output " << o << " (" << model.tensors[model.outputs[o]].name
                                        << ")";
  }
}

// float32 through 100 to 300 layers, summed in another order: the differences grow layer by layer (1e-5 of
// the scale after the first few, 3e-4 of it in the segmentation logits, which reach 1400); 1e-3 of each
// output's largest magnitude. A wrong operator is off by the order of that magnitude.
constexpr float kTolerance = 1e-3f;

TEST(PoseModels, DetectorOnXnnpackMatchesTheReference) { expect_close("pose_detection.tflite", kTolerance); }
TEST(PoseModels, LiteLandmarksOnXnnpackMatchTheReference) { expect_close("pose_landmark_lite.tflite", kTolerance); }
TEST(PoseModels, FullLandmarksOnXnnpackMatchTheReference) {
  if (marionette::testing::kAddressSanitizer) GTEST_SKIP() << "the reference run is too slow under AddressSanitizer";
  expect_close("pose_landmark_full.tflite", kTolerance);
}
TEST(PoseModels, HeavyLandmarksOnXnnpackMatchTheReference) {
  if (marionette::testing::kAddressSanitizer) GTEST_SKIP() << "the reference run is too slow under AddressSanitizer";
  expect_close("pose_landmark_heavy.tflite", kTolerance);
}

TEST(PoseModels, DetectorIsOneXnnpackSegmentThenItsConcatenations) {
  MARIONETTE_REQUIRE_MODELS();
  const XnnpackRuntime runtime(load_tflite(marionette::testing::model_file("pose_detection.tflite")), 1);
  EXPECT_EQ(runtime.xnnpack_segments(), 1);
  EXPECT_EQ(runtime.plain_operations(), 2);     // the two CONCATENATIONs
  EXPECT_EQ(runtime.folded_operations(), 182);  // 38 DENSIFY, 144 DEQUANTIZE
}

}  // namespace
}  // namespace marionette::nn
