#pragma once
// The fast runtime: the model as XNNPACK subgraphs on a pthreadpool. At load, operations whose inputs are all
// constant (DEQUANTIZE of fp16 weights, DENSIFY of sparse ones) are run once by the reference code and their
// results become XNNPACK's static weights; operations no graph output needs are dropped (a landmark model's
// segmentation mask and heatmap when only the landmarks are asked for). XNNPACK of 2022 has no
// concatenation: the operations it lacks run as plain code between XNNPACK segments, scheduled so that each
// XNNPACK segment is as long as the graph allows (the detector: one segment, then its two concatenations,
// which with their copies in and out cost 0.03 to 0.5 ms of its 12.9 ms a frame on one Zen 5 core at load 8).
#include <memory>
#include <span>
#include <vector>

#include "marionette/nn/model.hpp"

namespace marionette::nn {

class XnnpackRuntime {
 public:
  // `outputs`: which of the graph's outputs (indices into model.outputs) to compute; empty for all.
  // threads <= 1 runs on the calling thread alone.
  XnnpackRuntime(Model model, int threads, std::vector<int> outputs = {});
  ~XnnpackRuntime();
  XnnpackRuntime(XnnpackRuntime&&) noexcept;
  XnnpackRuntime& operator=(XnnpackRuntime&&) noexcept;

  const Model& model() const;
  std::span<float> input(std::size_t i);  // the graph's i-th input, to fill before run()
  void run();
  std::span<const float> output(std::size_t i) const;  // the graph's i-th output (one that was asked for)

  int xnnpack_segments() const;   // XNNPACK runtimes run in turn
  int plain_operations() const;   // operations run by the reference code at each run
  int folded_operations() const;  // operations run once at load

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace marionette::nn
