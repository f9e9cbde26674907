#pragma once
// Timing frames: the GPU's time, and the process's CPU time.
#include <array>

#include "marionette/render/gl.hpp"

namespace marionette {

// This process's CPU time, all threads (llvmpipe's included): on a busy machine, a measure that the other
// processes do not inflate.
double process_cpu_seconds();

// GPU time of a stretch of GL commands (GL_TIME_ELAPSED), read a few frames late so that asking never stalls.
class GpuTimer {
 public:
  GpuTimer();
  void begin();
  void end();
  // Milliseconds of the latest measured stretch whose result has arrived; 0 before the first.
  double milliseconds();

 private:
  static constexpr int kInFlight = 4;
  std::array<gl::Query, kInFlight> queries_;
  std::array<bool, kInFlight> pending_{};
  int next_ = 0;
  double latest_ = 0.0;
};

}  // namespace marionette
