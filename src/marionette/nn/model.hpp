#pragma once
// A neural network read from a TensorFlow Lite file (tflite_reader.hpp), as plain data: tensors, operations in
// execution order, the graph's inputs and outputs. Two runtimes run it: ReferenceInterpreter (plain loops, the
// definition of each operator's semantics) and XnnpackRuntime (XNNPACK, the fast one). Only the operators and
// types the MediaPipe pose models use are represented; the reader refuses the rest by name.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace marionette::nn {

enum class DataType : std::uint8_t { float32, float16, int32 };

// The operators, TFLite's semantics (tensors NHWC, filters OHWI).
enum class OpType : std::uint8_t {
  add,                // broadcasting
  concatenation,      // along `axis`
  conv_2d,            // inputs: data, filter [O, KH, KW, I], bias [O] (or -1)
  densify,            // a sparse constant to its dense form
  depth_to_space,     // `block_size`
  depthwise_conv_2d,  // filter [1, KH, KW, I * multiplier], bias
  dequantize,         // float16 to float32
  logistic,           // sigmoid
  max_pool_2d,        // `filter_w` x `filter_h`
  pad,                // paddings: a constant int32 [rank, 2]; zeros
  reshape,            // to the output's shape
  resize_bilinear,    // size: a constant int32 [2]; align_corners, half_pixel_centers
};
enum class Padding : std::uint8_t { same, valid };
enum class Activation : std::uint8_t { none, relu, relu_n1_to_1, relu6 };

using Shape = std::vector<int>;
// A tensor's elements; the index is the DataType (float16 as its IEEE bits).
using TensorData = std::variant<std::vector<float>, std::vector<std::uint16_t>, std::vector<std::int32_t>>;

// TFLite's sparse format (a variant of TACO): the dimensions in traversal order, each dense or compressed
// (CSR: segments into indices). Block sparsity is not represented (the reader refuses it).
struct SparseDimension {
  bool dense = true;
  int dense_size = 0;
  std::vector<int> segments, indices;
};
struct Sparsity {
  std::vector<int> traversal_order;
  std::vector<SparseDimension> dimensions;
};

struct Tensor {
  std::string name;
  Shape shape;
  DataType type = DataType::float32;
  std::optional<TensorData> data;  // a constant's elements (a sparse one's stored values); none for activations
  std::optional<Sparsity> sparsity;
};

struct Operation {
  OpType type = OpType::add;
  std::vector<int> inputs, outputs;  // tensor indices; -1 for an optional input left out (a bias)
  Padding padding = Padding::valid;
  int stride_w = 1, stride_h = 1, dilation_w = 1, dilation_h = 1;
  int filter_w = 1, filter_h = 1;  // pooling
  int axis = 0;                    // concatenation
  int block_size = 1;              // depth_to_space
  bool align_corners = false, half_pixel_centers = false;
  Activation activation = Activation::none;  // fused
};

struct Model {
  std::string name;  // the file, for messages
  std::vector<Tensor> tensors;
  std::vector<Operation> operations;
  std::vector<int> inputs, outputs;
};

// TFLite's name of the operator ("CONV_2D").
std::string_view op_name(OpType type);
std::int64_t element_count(const Shape& shape);
std::string format_shape(const Shape& shape);  // "[1, 256, 256, 3]"

// Every rule the runtimes rely on, so that no run reads or writes out of bounds: indices in range, operations
// in an order where each input exists before it is read, each tensor written once, types, shapes (every
// output's shape is what its operation makes of its inputs), constants' sizes, sparse tensors' index arrays.
// InputError "MODEL: operator 12 (CONV_2D): filter [8, 3, 3, 4] needs 4 input channels, input has 3".
void check_model(const Model& model);

// The dense (row-major) index of each value a sparse tensor stores, in storage order, after checking its
// index arrays against its shape: InputError "WHERE: ..." otherwise.
std::vector<std::int64_t> sparse_positions(const Tensor& tensor, const std::string& where);

// The output extent of a convolution or pooling window along one axis, and the padding before it.
int window_output_size(int input, int filter, int stride, int dilation, Padding padding);
int window_padding_before(int input, int filter, int stride, int dilation, Padding padding);

}  // namespace marionette::nn
