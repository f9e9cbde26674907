// The reference operators on cases worked out by hand: TFLite's padding, resize sampling, depth to space,
// half floats, sparse tensors.
#include "marionette/nn/reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "marionette/io/input_error.hpp"
#include "model_builder.hpp"

namespace marionette::nn {
namespace {

using testing::make;
using testing::ModelBuilder;

std::vector<float> run(Model model, const std::vector<std::vector<float>>& inputs) {
  ReferenceInterpreter interpreter(std::move(model));
  for (std::size_t i = 0; i < inputs.size(); ++i)
    std::copy(inputs[i].begin(), inputs[i].end(), interpreter.input(i).begin());
  interpreter.run();
  const auto out = interpreter.output(0);
  return {out.begin(), out.end()};
}

TEST(Reference, SamePaddingCountsTheTapsInside) {
  ModelBuilder b;
  const int in = b.input({1, 3, 3, 1});
  Operation conv = make(OpType::conv_2d);
  conv.padding = Padding::same;
  const int out =
      b.op(conv, {in, b.constant({1, 3, 3, 1}, std::vector<float>(9, 1.0f)), b.constant({1}, std::vector<float>{0.5f})},
           {1, 3, 3, 1});
  b.output(out);
  EXPECT_EQ(run(b.model(), {std::vector<float>(9, 1.0f)}),
            (std::vector<float>{4.5f, 6.5f, 4.5f, 6.5f, 9.5f, 6.5f, 4.5f, 6.5f, 4.5f}));
}

TEST(Reference, SamePaddingWithStrideTwoPadsAfterFirst) {
  // 4 wide, 3x3 filter, stride 2: output 2, total padding 1, put after (TFLite puts the odd one after).
  EXPECT_EQ(window_output_size(4, 3, 2, 1, Padding::same), 2);
  EXPECT_EQ(window_padding_before(4, 3, 2, 1, Padding::same), 0);
  EXPECT_EQ(window_padding_before(5, 3, 2, 1, Padding::same), 1);
  EXPECT_EQ(window_output_size(5, 3, 2, 1, Padding::valid), 2);
  EXPECT_EQ(window_output_size(7, 3, 1, 2, Padding::valid), 3);
}

TEST(Reference, FusedRelu6Clamps) {
  ModelBuilder b;
  const int x = b.input({4});
  Operation add = make(OpType::add);
  add.activation = Activation::relu6;
  b.output(b.op(add, {x, b.constant({1}, std::vector<float>{1.0f})}, {4}));
  EXPECT_EQ(run(b.model(), {{-3.0f, 0.5f, 4.0f, 9.0f}}), (std::vector<float>{0.0f, 1.5f, 5.0f, 6.0f}));
}

TEST(Reference, ResizeBilinearHalfPixelCentres) {
  ModelBuilder b;
  const int x = b.input({1, 1, 2, 1});
  Operation resize = make(OpType::resize_bilinear);
  resize.half_pixel_centers = true;
  b.output(b.op(resize, {x, b.ints({1, 4})}, {1, 1, 4, 1}));
  // Output x 0..3 samples input x -0.25, 0.25, 0.75, 1.25, clamped to the edges.
  EXPECT_EQ(run(b.model(), {{0.0f, 1.0f}}), (std::vector<float>{0.0f, 0.25f, 0.75f, 1.0f}));
}

TEST(Reference, ResizeBilinearAlignCorners) {
  ModelBuilder b;
  const int x = b.input({1, 1, 2, 1});
  Operation resize = make(OpType::resize_bilinear);
  resize.align_corners = true;
  b.output(b.op(resize, {x, b.ints({1, 3})}, {1, 1, 3, 1}));
  EXPECT_EQ(run(b.model(), {{0.0f, 1.0f}}), (std::vector<float>{0.0f, 0.5f, 1.0f}));
}

TEST(Reference, DepthToSpaceMovesChannelBlocksToPixels) {
  ModelBuilder b;
  const int x = b.input({1, 1, 1, 4});
  Operation d2s = make(OpType::depth_to_space);
  d2s.block_size = 2;
  b.output(b.op(d2s, {x}, {1, 2, 2, 1}));
  EXPECT_EQ(run(b.model(), {{1, 2, 3, 4}}), (std::vector<float>{1, 2, 3, 4}));
}

TEST(Reference, ConcatenationAlongTheMiddleAxis) {
  ModelBuilder b;
  const int x = b.input({2, 1, 2}), y = b.input({2, 2, 2});
  Operation concat = make(OpType::concatenation);
  concat.axis = -2;
  b.output(b.op(concat, {x, y}, {2, 3, 2}));
  EXPECT_EQ(run(b.model(), {{1, 2, 3, 4}, {5, 6, 7, 8, 9, 10, 11, 12}}),
            (std::vector<float>{1, 2, 5, 6, 7, 8, 3, 4, 9, 10, 11, 12}));
}

TEST(Reference, HalfFloats) {
  EXPECT_EQ(half_to_float(0x3c00), 1.0f);
  EXPECT_EQ(half_to_float(0xc000), -2.0f);
  EXPECT_EQ(half_to_float(0x3555), 0.333251953125f);
  EXPECT_EQ(half_to_float(0x0001), 5.9604644775390625e-8f);  // the smallest subnormal
  EXPECT_EQ(half_to_float(0x7bff), 65504.0f);
  EXPECT_TRUE(std::isinf(half_to_float(0x7c00)));
}

TEST(Reference, DensifyACompressedRow) {
  // 2 x 3, rows dense, columns CSR: row 0 holds columns 0 and 2, row 1 column 1.
  ModelBuilder b;
  const int sparse = b.constant({2, 3}, std::vector<float>{1, 2, 3});
  b.model().tensors[sparse].sparsity = Sparsity{{0, 1}, {{true, 2, {}, {}}, {false, 0, {0, 2, 3}, {0, 2, 1}}}};
  const int dense = b.op(make(OpType::densify), {sparse}, {2, 3});
  const int x = b.input({2, 3});
  b.output(b.op(make(OpType::add), {dense, x}, {2, 3}));
  EXPECT_EQ(run(b.model(), {std::vector<float>(6, 0.0f)}), (std::vector<float>{1, 0, 2, 0, 3, 0}));
}

TEST(Reference, SparseIndicesOutOfRangeAreRefused) {
  ModelBuilder b;
  const int sparse = b.constant({2, 3}, std::vector<float>{1, 2, 3});
  b.model().tensors[sparse].sparsity = Sparsity{{0, 1}, {{true, 2, {}, {}}, {false, 0, {0, 2, 3}, {0, 3, 1}}}};
  b.output(b.op(make(OpType::densify), {sparse}, {2, 3}));
  try {
    check_model(b.model());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "test: tensor 0: sparsity: dimension 1: index 3 outside 0..2");
  }
}

TEST(Reference, PoolingWindowsLargerThanTheInput) {
  // Found by fuzz_tflite (a window of 10^9 took minutes): the window is clipped to the input, and bounded.
  ModelBuilder b;
  const int x = b.input({1, 3, 3, 1});
  Operation pool = make(OpType::max_pool_2d);
  pool.padding = Padding::same;
  pool.filter_h = pool.filter_w = 250;
  b.output(b.op(pool, {x}, {1, 3, 3, 1}));
  EXPECT_EQ(run(b.model(), {{1, 2, 3, 4, 9, 5, 6, 7, 8}}), std::vector<float>(9, 9.0f));
  for (const auto& [h, stride, message] :
       {std::tuple{300, 1, "test: operator 0 (MAX_POOL_2D): pooling window 300x250 is above 65536 cells"},
        {250, 1 << 21, "test: operator 0 (MAX_POOL_2D): stride_h 2097152 is above 1048576"}}) {
    b.model().operations[0].filter_h = h;
    b.model().operations[0].stride_h = stride;
    try {
      check_model(b.model());
      ADD_FAILURE() << "no error for " << h;
    } catch (const InputError& e) {
      EXPECT_STREQ(e.what(), message);
    }
  }
}

TEST(Reference, SparseSegmentsBeyondTheIndicesAreRefused) {
  // Found by fuzz_tflite: a middle segment past the index array, the last one right.
  ModelBuilder b;
  const int sparse = b.constant({2, 3}, std::vector<float>{1, 2, 3});
  b.model().tensors[sparse].sparsity = Sparsity{{0, 1}, {{true, 2, {}, {}}, {false, 0, {0, 10, 3}, {0, 2, 1}}}};
  b.output(b.op(make(OpType::densify), {sparse}, {2, 3}));
  try {
    check_model(b.model());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "test: tensor 0: sparsity: dimension 1's segments decrease at 1");
  }
}

TEST(Reference, DensifyWithoutItsInputIsRefused) {
  // Found by fuzz_tflite in CI: an absent input (-1) was indexed as tensor -1 before any check.
  ModelBuilder b;
  b.output(b.op(make(OpType::densify), {-1}, {2, 3}));
  try {
    check_model(b.model());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "test: operator 0 (DENSIFY): input 0 is missing");
  }
}

}  // namespace
}  // namespace marionette::nn
