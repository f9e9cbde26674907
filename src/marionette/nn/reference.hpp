#pragma once
// The reference runtime: each operator as plain loops over NHWC floats, TFLite's semantics (SAME and VALID
// padding, fused activations, half_pixel_centers and align_corners), written to be read, not to be fast.
// XnnpackRuntime is tested against it operator by operator and model by model, and uses it for the operations
// XNNPACK lacks (CONCATENATION) and to fold constants (DEQUANTIZE, DENSIFY) at load.
#include <span>
#include <vector>

#include "marionette/nn/model.hpp"

namespace marionette::nn {

// Runs one operation of a checked model; `values` holds every tensor's elements (an entry per tensor, its
// type's alternative), the inputs filled; the outputs are resized and written.
void run_reference(const Model& model, const Operation& op, std::vector<TensorData>& values);

// IEEE half-precision bits to float.
float half_to_float(std::uint16_t bits);

// The whole model, operation after operation.
class ReferenceInterpreter {
 public:
  explicit ReferenceInterpreter(Model model);  // checks it (check_model)
  const Model& model() const { return model_; }
  std::span<float> input(std::size_t i);  // the graph's i-th input, to fill before run()
  void run();
  std::span<const float> output(std::size_t i) const;  // the graph's i-th output after run()

 private:
  Model model_;
  std::vector<TensorData> values_;
};

}  // namespace marionette::nn
