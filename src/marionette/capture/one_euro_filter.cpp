#include "marionette/capture/one_euro_filter.hpp"

#include <cmath>
#include <numbers>
#include <vector>

namespace marionette {
namespace {

double smoothing(double cutoff, double period) {
  const double tau = 1.0 / (2.0 * std::numbers::pi * cutoff);
  return 1.0 / (1.0 + tau / period);
}

}  // namespace

bool OneEuroParameters::valid() const {
  return std::isfinite(min_cutoff) && min_cutoff > 0.0 && std::isfinite(beta) && beta >= 0.0 &&
         std::isfinite(d_cutoff) && d_cutoff > 0.0;
}

double OneEuroFilter::filter(double x, double time) {
  if (!previous_time_ || !(time > *previous_time_)) {
    previous_time_ = time;
    value_ = x;
    speed_ = 0.0;
    return x;
  }
  const double period = time - *previous_time_;
  previous_time_ = time;
  const double speed = (x - value_) / period;
  speed_ += smoothing(parameters_.d_cutoff, period) * (speed - speed_);
  const double cutoff = parameters_.min_cutoff + parameters_.beta * std::abs(speed_);
  value_ += smoothing(cutoff, period) * (x - value_);
  return value_;
}

bool LandmarkFilterJob::validate() const {
  if (input == nullptr || output == nullptr || !parameters.valid() || !std::isfinite(min_visibility)) return false;
  for (const auto& frame : input->frames)
    if (frame && !(input->height > 0)) return false;
  return true;
}

bool LandmarkFilterJob::run() const {
  if (!validate()) return false;
  // Per landmark: image x, y, z and world x, y, z.
  constexpr int kCoordinates = 6;
  std::vector<OneEuroFilter> filters(kBodyLandmarkCount * kCoordinates, OneEuroFilter(parameters));
  std::vector<char> seen(kBodyLandmarkCount, 0);
  const double height = input->height;
  if (output != input) *output = *input;
  for (auto& frame : output->frames) {
    if (!frame) {
      for (OneEuroFilter& f : filters) f.reset();
      continue;
    }
    for (int i = 0; i < kBodyLandmarkCount; ++i) {
      OneEuroFilter* f = &filters[static_cast<std::size_t>(i * kCoordinates)];
      if (!seen[static_cast<std::size_t>(i)])
        for (int k = 0; k < kCoordinates; ++k) f[k].reset();
      ImageLandmark& image = frame->image[static_cast<std::size_t>(i)];
      seen[static_cast<std::size_t>(i)] = image.visibility >= min_visibility;
      const auto run_one = [&](OneEuroFilter& filter, float value, double unit) {
        return static_cast<float>(filter.filter(value / unit, frame->time) * unit);
      };
      image.x = run_one(f[0], image.x, height);
      image.y = run_one(f[1], image.y, height);
      image.z = run_one(f[2], image.z, height);
      if (frame->world) {
        Eigen::Vector3f& p = (*frame->world)[static_cast<std::size_t>(i)];
        for (int k = 0; k < 3; ++k) p[k] = run_one(f[3 + k], p[k], 1.0);
      }
    }
  }
  return true;
}

}  // namespace marionette
