#pragma once
// Small models built in code for the operator tests: tensors with random or given contents, one operation or
// a few, the graph's inputs and outputs.
#include <random>
#include <vector>

#include "marionette/nn/model.hpp"

namespace marionette::nn::testing {

class ModelBuilder {
 public:
  explicit ModelBuilder(unsigned seed = 1) : random_(seed) { model_.name = "test"; }

  int input(Shape shape) {
    const int t = tensor(std::move(shape));
    model_.inputs.push_back(t);
    return t;
  }
  int tensor(Shape shape, DataType type = DataType::float32) {
    model_.tensors.push_back(
        {"t" + std::to_string(model_.tensors.size()), std::move(shape), type, std::nullopt, std::nullopt});
    return static_cast<int>(model_.tensors.size()) - 1;
  }
  int constant(Shape shape, TensorData data) {
    const int t = tensor(std::move(shape), static_cast<DataType>(data.index()));
    model_.tensors[t].data = std::move(data);
    return t;
  }
  int random_constant(Shape shape, float scale = 1.0f) {
    std::vector<float> values(static_cast<std::size_t>(element_count(shape)));
    for (float& v : values) v = uniform() * scale;
    return constant(std::move(shape), std::move(values));
  }
  int ints(std::vector<std::int32_t> values) {
    const int n = static_cast<int>(values.size());
    return constant({n}, std::move(values));
  }
  // An operation writing a new tensor of `shape`; returns the tensor.
  int op(Operation o, std::vector<int> inputs, Shape shape, DataType type = DataType::float32) {
    const int out = tensor(std::move(shape), type);
    o.inputs = std::move(inputs);
    o.outputs = {out};
    model_.operations.push_back(std::move(o));
    return out;
  }
  void output(int t) { model_.outputs.push_back(t); }
  float uniform() { return std::uniform_real_distribution<float>(-1.0f, 1.0f)(random_); }
  Model& model() { return model_; }

 private:
  Model model_;
  std::mt19937 random_;
};

inline Operation make(OpType type) {
  Operation o;
  o.type = type;
  return o;
}

}  // namespace marionette::nn::testing
