// The One Euro filter against issue 14's goal: on a still landmark with noise, the frame-to-frame jitter at least
// 3x lower; on a step, at most one frame of lag. Lag is defined as the frames from the step's first frame until
// the output first passes half the step (0: at the step's own frame).
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/capture/one_euro_filter.hpp"

namespace marionette {
namespace {

constexpr double kFps = 30.0;

// The RMS of the frame-to-frame change, after the first second (the filter's start).
double jitter(const std::vector<double>& x) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 31; i < x.size(); ++i, ++count) sum += (x[i] - x[i - 1]) * (x[i] - x[i - 1]);
  return std::sqrt(sum / count);
}

std::vector<double> filtered(const std::vector<double>& x, const OneEuroParameters& parameters = {}) {
  OneEuroFilter filter(parameters);
  std::vector<double> y;
  for (std::size_t i = 0; i < x.size(); ++i) y.push_back(filter.filter(x[i], static_cast<double>(i) / kFps));
  return y;
}

int lag(double step, const OneEuroParameters& parameters = {}) {
  std::vector<double> x(30, 0.0);
  x.resize(60, step);
  const std::vector<double> y = filtered(x, parameters);
  for (int i = 30; i < 60; ++i)
    if (y[static_cast<std::size_t>(i)] >= step / 2.0) return i - 30;
  return 30;
}

std::vector<double> still(double sigma, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> x(900);
  for (double& v : x) v = 0.7 + noise(random);
  return x;
}

TEST(OneEuroFilter, StillNoisySignalJitterFallsAtLeastThreefold) {
  for (double sigma : {0.005, 0.01, 0.02}) {
    const std::vector<double> x = still(sigma, 7);
    const double ratio = jitter(x) / jitter(filtered(x));
    std::printf("figure: noise %.3f m: jitter %.2fx lower\n", sigma, ratio);
    EXPECT_GE(ratio, 3.0) << sigma;
  }
}

TEST(OneEuroFilter, StepLagsAtMostOneFrame) {
  for (double step : {0.02, 0.05, 0.2, 1.0, -0.3}) {
    const double size = std::abs(step);
    std::vector<double> x(30, 0.0);
    x.resize(60, step);
    const std::vector<double> y = filtered(x);
    int frames = 30;
    for (int i = 30; i < 60 && frames == 30; ++i)
      if (std::abs(y[static_cast<std::size_t>(i)]) >= size / 2.0) frames = i - 30;
    EXPECT_LE(frames, 1) << step;
    // The output settles on the step and does not overshoot it.
    EXPECT_NEAR(y.back(), step, 1e-3 * size);
    for (double v : y) EXPECT_LE(std::abs(v), size * (1.0 + 1e-9));
  }
  // A plain low-pass at the still signal's cutoff (beta 0) lags far more: the speed term is what keeps lag down.
  EXPECT_GE(lag(0.2, {.min_cutoff = 1.0, .beta = 0.0, .d_cutoff = 2.0}), 3);
  EXPECT_EQ(lag(0.2), 0);
}

TEST(OneEuroFilter, FirstSampleAndResetPassThrough) {
  OneEuroFilter filter;
  EXPECT_EQ(filter.filter(3.0, 0.0), 3.0);
  EXPECT_LT(filter.filter(4.0, 1.0 / kFps), 4.0);
  filter.reset();
  EXPECT_EQ(filter.filter(9.0, 2.0 / kFps), 9.0);
  // A time that does not advance restarts rather than dividing by zero.
  EXPECT_EQ(filter.filter(5.0, 2.0 / kFps), 5.0);
  EXPECT_FALSE((OneEuroParameters{.min_cutoff = 0.0, .beta = 1.0, .d_cutoff = 1.0}.valid()));
  EXPECT_FALSE((OneEuroParameters{.min_cutoff = 1.0, .beta = -1.0, .d_cutoff = 1.0}.valid()));
}

LandmarkSequence noisy_sequence(int frames, double sigma_metres, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  LandmarkSequence s;
  s.width = 640;
  s.height = 480;
  s.fps = kFps;
  for (int f = 0; f < frames; ++f) {
    LandmarkFrame frame;
    frame.time = f / kFps;
    frame.world.emplace();
    for (int i = 0; i < kBodyLandmarkCount; ++i) {
      const auto k = static_cast<std::size_t>(i);
      frame.image[k] = {static_cast<float>(300.0 + i + 480.0 * sigma_metres * noise(random)),
                        static_cast<float>(200.0 + 480.0 * sigma_metres * noise(random)), 0.0f, 1.0f};
      (*frame.world)[k] = Eigen::Vector3f(static_cast<float>(0.01 * i + sigma_metres * noise(random)),
                                          static_cast<float>(sigma_metres * noise(random)), 0.2f);
    }
    s.frames.emplace_back(std::move(frame));
  }
  return s;
}

TEST(LandmarkFilterJob, FiltersEveryCoordinateAndRestartsAfterAGap) {
  LandmarkSequence input = noisy_sequence(300, 0.01, 3);
  input.frames[150].reset();  // no person
  LandmarkSequence output;
  ASSERT_TRUE((LandmarkFilterJob{&input, {}, 0.5f, &output}.run()));
  ASSERT_EQ(output.frames.size(), input.frames.size());
  EXPECT_FALSE(output.frames[150]);
  // Right after the gap the landmarks start again where they are.
  EXPECT_EQ(output.frames[151]->image[4].x, input.frames[151]->image[4].x);
  EXPECT_EQ((*output.frames[151]->world)[4], (*input.frames[151]->world)[4]);
  const auto series = [](const LandmarkSequence& s, auto get) {
    std::vector<double> v;
    for (int f = 0; f < 150; ++f) v.push_back(get(*s.frames[static_cast<std::size_t>(f)]));
    return v;
  };
  const auto image_x = [](const LandmarkFrame& f) { return static_cast<double>(f.image[5].x); };
  const auto world_y = [](const LandmarkFrame& f) { return static_cast<double>((*f.world)[5].y()); };
  EXPECT_GE(jitter(series(input, image_x)) / jitter(series(output, image_x)), 3.0);
  EXPECT_GE(jitter(series(input, world_y)) / jitter(series(output, world_y)), 3.0);
  // In place too; a sequence with frames but no height is refused.
  LandmarkSequence in_place = input;
  ASSERT_TRUE((LandmarkFilterJob{&in_place, {}, 0.5f, &in_place}.run()));
  EXPECT_EQ(in_place.frames[100]->image[5].x, output.frames[100]->image[5].x);
  input.height = 0;
  EXPECT_FALSE((LandmarkFilterJob{&input, {}, 0.5f, &output}.validate()));
}

}  // namespace
}  // namespace marionette
