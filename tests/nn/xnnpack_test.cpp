// Every operator on XNNPACK against the reference code, on random tensors: within 1e-5 of the largest
// magnitude of the reference's output (float32 sums in another order), 1 and 2 threads.
#include "marionette/nn/xnnpack_runtime.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "marionette/nn/reference.hpp"
#include "model_builder.hpp"

namespace marionette::nn {
namespace {

using testing::make;
using testing::ModelBuilder;

// Runs both with the same random inputs; compares every output.
void expect_same(ModelBuilder& b, float tolerance = 1e-5f) {
  for (int threads : {1, 2}) {
    ReferenceInterpreter reference(b.model());
    XnnpackRuntime xnnpack(b.model(), threads);
    for (std::size_t i = 0; i < b.model().inputs.size(); ++i) {
      auto in = reference.input(i);
      for (float& v : in) v = b.uniform();
      std::copy(in.begin(), in.end(), xnnpack.input(i).begin());
    }
    reference.run();
    xnnpack.run();
    for (std::size_t o = 0; o < b.model().outputs.size(); ++o) {
      const auto want = reference.output(o), got = xnnpack.output(o);
      ASSERT_EQ(want.size(), got.size());
      float scale = 1.0f;
      for (float v : want) scale = std::max(scale, std::abs(v));
      float worst = 0;
      for (std::size_t i = 0; i < want.size(); ++i) worst = std::max(worst, std::abs(want[i] - got[i]));
      EXPECT_LE(worst, tolerance * scale) << "output " << o << ", " << threads << " threads";
    }
  }
}

Operation window(OpType type, Padding padding, int stride, int dilation = 1, Activation a = Activation::none) {
  Operation o = make(type);
  o.padding = padding;
  o.stride_h = o.stride_w = stride;
  o.dilation_h = o.dilation_w = dilation;
  o.activation = a;
  return o;
}

Shape window_shape(const Shape& in, int kh, int kw, const Operation& o, int channels) {
  return {in[0], window_output_size(in[1], kh, o.stride_h, o.dilation_h, o.padding),
          window_output_size(in[2], kw, o.stride_w, o.dilation_w, o.padding), channels};
}

struct ConvCase {
  Padding padding;
  int stride, dilation;
  Activation activation;
  bool bias;
};

TEST(Xnnpack, Conv2d) {
  for (const ConvCase& c :
       {ConvCase{Padding::same, 1, 1, Activation::relu6, true}, ConvCase{Padding::valid, 2, 1, Activation::none, true},
        ConvCase{Padding::same, 2, 1, Activation::relu, false},
        ConvCase{Padding::same, 1, 2, Activation::relu_n1_to_1, true}}) {
    ModelBuilder b;
    const Shape in{1, 9, 10, 5};
    const Operation o = window(OpType::conv_2d, c.padding, c.stride, c.dilation, c.activation);
    const int x = b.input(in);
    const int f = b.random_constant({7, 3, 3, 5});
    const int bias = c.bias ? b.random_constant({7}) : -1;
    b.output(b.op(o, {x, f, bias}, window_shape(in, 3, 3, o, 7)));
    expect_same(b);
  }
}

TEST(Xnnpack, DepthwiseConv2d) {
  for (const ConvCase& c :
       {ConvCase{Padding::same, 1, 1, Activation::relu6, true}, ConvCase{Padding::valid, 2, 1, Activation::none, true},
        ConvCase{Padding::same, 2, 1, Activation::none, false},
        ConvCase{Padding::valid, 1, 2, Activation::relu, true}}) {
    ModelBuilder b;
    const Shape in{1, 8, 9, 6};
    const Operation o = window(OpType::depthwise_conv_2d, c.padding, c.stride, c.dilation, c.activation);
    const int x = b.input(in);
    const int f = b.random_constant({1, 3, 3, 12});  // depth multiplier 2
    const int bias = c.bias ? b.random_constant({12}) : -1;
    b.output(b.op(o, {x, f, bias}, window_shape(in, 3, 3, o, 12)));
    expect_same(b);
  }
}

TEST(Xnnpack, MaxPool2d) {
  for (const auto& [padding, size] : {std::pair{Padding::valid, 2}, std::pair{Padding::same, 3}}) {
    ModelBuilder b;
    const Shape in{1, 7, 8, 3};
    Operation o = window(OpType::max_pool_2d, padding, 2);
    o.filter_h = o.filter_w = size;
    b.output(b.op(o, {b.input(in)}, window_shape(in, size, size, o, 3)));
    expect_same(b);
  }
}

TEST(Xnnpack, AddSameShapeAndBroadcast) {
  ModelBuilder b;
  Operation o = make(OpType::add);
  o.activation = Activation::relu6;
  const int x = b.input({1, 4, 5, 3});
  b.output(b.op(o, {x, b.input({1, 4, 5, 3})}, {1, 4, 5, 3}));
  b.output(b.op(make(OpType::add), {x, b.random_constant({3})}, {1, 4, 5, 3}));
  expect_same(b);
}

TEST(Xnnpack, PadReshapeLogistic) {
  ModelBuilder b;
  const int x = b.input({1, 3, 4, 2});
  const int padded =
      b.op(make(OpType::pad), {x, b.constant({4, 2}, std::vector<std::int32_t>{0, 0, 1, 2, 2, 1, 0, 0})}, {1, 6, 7, 2});
  const int flat = b.op(make(OpType::reshape), {padded, b.ints({1, 84})}, {1, 84});
  b.output(b.op(make(OpType::logistic), {flat}, {1, 84}));
  expect_same(b);
}

TEST(Xnnpack, ResizeBilinearEveryMode) {
  for (int mode = 0; mode < 3; ++mode) {
    ModelBuilder b;
    Operation o = make(OpType::resize_bilinear);
    o.half_pixel_centers = mode == 0;
    o.align_corners = mode == 1;
    b.output(b.op(o, {b.input({1, 4, 5, 3}), b.ints({9, 7})}, {1, 9, 7, 3}));
    expect_same(b);
  }
}

TEST(Xnnpack, DepthToSpace) {
  ModelBuilder b;
  Operation o = make(OpType::depth_to_space);
  o.block_size = 2;
  b.output(b.op(o, {b.input({1, 3, 4, 8})}, {1, 6, 8, 2}));
  expect_same(b);
}

TEST(Xnnpack, ConcatenationRunsAsPlainCodeBetweenSegments) {
  ModelBuilder b;
  const int x = b.input({1, 4, 3});
  const int y = b.op(make(OpType::logistic), {x}, {1, 4, 3});
  Operation concat = make(OpType::concatenation);
  concat.axis = 1;
  const int joined = b.op(concat, {x, y}, {1, 8, 3});
  b.output(b.op(make(OpType::add), {joined, b.random_constant({3})}, {1, 8, 3}));  // after it: a second segment
  expect_same(b);
  const XnnpackRuntime runtime(b.model(), 1);
  EXPECT_EQ(runtime.xnnpack_segments(), 2);
  EXPECT_EQ(runtime.plain_operations(), 1);
}

TEST(Xnnpack, Fp16AndSparseWeightsAreFoldedAtLoad) {
  ModelBuilder b;
  // Half-float weights, a quarter of them stored (every 4th input channel), densified then dequantized.
  std::vector<std::uint16_t> stored;
  std::vector<int> segments{0}, indices;
  for (int o = 0; o < 6; ++o) {
    for (int i = o % 4; i < 8; i += 4)
      stored.push_back(static_cast<std::uint16_t>(0x3800 + 97 * (o * 8 + i))), indices.push_back(i);
    segments.push_back(static_cast<int>(indices.size()));
  }
  const int sparse = b.constant({6, 1, 1, 8}, stored);
  b.model().tensors[sparse].sparsity =
      Sparsity{{0, 1, 2, 3}, {{true, 6, {}, {}}, {true, 1, {}, {}}, {true, 1, {}, {}}, {false, 0, segments, indices}}};
  const int dense = b.op(make(OpType::densify), {sparse}, {6, 1, 1, 8}, DataType::float16);
  const int weights = b.op(make(OpType::dequantize), {dense}, {6, 1, 1, 8});
  const int x = b.input({1, 5, 5, 8});
  b.output(b.op(make(OpType::conv_2d), {x, weights, b.random_constant({6})}, {1, 5, 5, 6}));
  expect_same(b);
  const XnnpackRuntime runtime(b.model(), 1);
  EXPECT_EQ(runtime.folded_operations(), 2);
  EXPECT_EQ(runtime.xnnpack_segments(), 1);
  EXPECT_EQ(runtime.plain_operations(), 0);
}

TEST(Xnnpack, OnlyTheOutputsAskedForAreComputed) {
  ModelBuilder b;
  const int x = b.input({1, 4});
  b.output(b.op(make(OpType::logistic), {x}, {1, 4}));
  b.output(b.op(make(OpType::add), {x, x}, {1, 4}));
  XnnpackRuntime runtime(b.model(), 1, {1});
  std::fill(runtime.input(0).begin(), runtime.input(0).end(), 1.5f);
  runtime.run();
  EXPECT_EQ(runtime.output(1)[3], 3.0f);
  EXPECT_THROW((void)runtime.output(0), std::logic_error);
}

}  // namespace
}  // namespace marionette::nn
