#pragma once
// The One Euro filter (Casiez, Roussel and Vogel, "1 Euro Filter: A Simple Speed-based Low-pass Filter for
// Noisy Input in Interactive Systems", CHI 2012): a first-order low-pass filter whose cutoff rises with the
// signal's speed, so that a still signal is smoothed hard (jitter) and a moving one is followed closely (lag).
//   cutoff = min_cutoff + beta |dx/dt filtered at d_cutoff|,  alpha = 1 / (1 + tau / Te),  tau = 1 / (2 pi cutoff)
// with Te the time since the previous sample.
#include <optional>

#include "marionette/capture/landmarks.hpp"

namespace marionette {

// The defaults meet issue 14's goal at 30 frames a second (tests/capture/one_euro_filter_test.cpp): on a still
// landmark with white noise of 1 cm (metres; image landmarks are filtered in image heights, where 1 cm is
// about 1/170 of a person who fills the frame's height) the frame-to-frame jitter falls 4.6x (3.3x at 2 cm);
// after a step of 2 cm or more the output passes half the step at the step's frame or the next one (a lag of at
// most one frame; none from 10 cm up). A signal moving steadily at 0.35 units a second (a walk across a 4 m
// view) trails by 18 ms. Of the settings that meet the goal, these had the lowest fitting error on the
// synthetic walks (min_cutoff 1 Hz, beta 5, d_cutoff 2 Hz trailed by 35 ms: 2.3 mm more PA-MPJPE, hips 2.5 cm
// further off).
struct OneEuroParameters {
  double min_cutoff = 0.7;  // Hz: the cutoff of a still signal
  double beta = 15.0;       // Hz per (unit / second): how much speed raises the cutoff
  double d_cutoff = 1.0;    // Hz: the cutoff of the speed estimate

  // All finite and positive (beta may be 0).
  bool valid() const;
};

class OneEuroFilter {
 public:
  explicit OneEuroFilter(const OneEuroParameters& parameters = {}) : parameters_(parameters) {}
  // The filtered value of `x` at `time` (seconds). The first sample after construction or reset() is passed
  // through; a time that does not advance restarts the filter from `x`.
  double filter(double x, double time);
  void reset() { previous_time_.reset(); }

 private:
  OneEuroParameters parameters_;
  std::optional<double> previous_time_;
  double value_ = 0.0, speed_ = 0.0;
};

// Every coordinate of a landmark sequence filtered (each coordinate of each landmark its own filter): the
// image landmarks' x and y in image heights (so that one set of parameters fits both), their z likewise, and the
// world landmarks in metres; visibility passes through. The filters restart after a frame with no person, and a
// landmark's when it was below `min_visibility` in the previous frame (it may have jumped while unseen).
struct LandmarkFilterJob {
  const LandmarkSequence* input = nullptr;
  OneEuroParameters parameters;
  float min_visibility = 0.0f;
  LandmarkSequence* output = nullptr;  // may be `input`

  // Input and output given, valid parameters, a positive height where frames have image landmarks.
  bool validate() const;
  bool run() const;
};

}  // namespace marionette
