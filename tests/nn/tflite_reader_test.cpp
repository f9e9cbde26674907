// Reading .tflite files built here with FlatBuffers' generated code (tflite.fbs): a valid one runs; damaged
// ones (truncated, indices out of range, wrong buffer sizes, shapes that do not follow, operators we lack) get
// InputError with a message naming the file and the fault, never a crash.
#include "marionette/nn/tflite_reader.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "marionette/io/input_error.hpp"
#include "marionette/nn/reference.hpp"
#include "marionette/nn/tflite_generated.h"

namespace marionette::nn {
namespace {

namespace fb = marionette::tflite;

std::vector<std::uint8_t> floats_as_bytes(const std::vector<float>& v) {
  std::vector<std::uint8_t> bytes(v.size() * 4);
  std::memcpy(bytes.data(), v.data(), bytes.size());
  return bytes;
}

// A 1x1 convolution of a [1, 2, 2, 2] input by a [1, 1, 1, 2] filter of (1, 2) plus a bias of 0.5.
fb::ModelT tiny_model() {
  fb::ModelT m;
  m.version = 3;
  auto code = std::make_unique<fb::OperatorCodeT>();
  code->builtin_code = fb::BuiltinOperator::CONV_2D;
  code->deprecated_builtin_code = 3;
  m.operator_codes.push_back(std::move(code));
  m.buffers.push_back(std::make_unique<fb::BufferT>());  // 0: the empty sentinel
  for (const std::vector<float>& data : {std::vector<float>{1, 2}, std::vector<float>{0.5f}}) {
    auto buffer = std::make_unique<fb::BufferT>();
    buffer->data = floats_as_bytes(data);
    m.buffers.push_back(std::move(buffer));
  }
  auto graph = std::make_unique<fb::SubGraphT>();
  const auto tensor = [&](std::vector<int> shape, std::uint32_t buffer) {
    auto t = std::make_unique<fb::TensorT>();
    t->shape = std::move(shape);
    t->type = fb::TensorType::FLOAT32;
    t->buffer = buffer;
    t->name = "t" + std::to_string(graph->tensors.size());
    graph->tensors.push_back(std::move(t));
  };
  tensor({1, 2, 2, 2}, 0);
  tensor({1, 1, 1, 2}, 1);
  tensor({1}, 2);
  tensor({1, 2, 2, 1}, 0);
  graph->inputs = {0};
  graph->outputs = {3};
  auto op = std::make_unique<fb::OperatorT>();
  op->opcode_index = 0;
  op->inputs = {0, 1, 2};
  op->outputs = {3};
  fb::Conv2DOptionsT options;
  options.padding = fb::Padding::VALID;
  options.stride_w = options.stride_h = 1;
  op->builtin_options.Set(options);
  graph->operators.push_back(std::move(op));
  m.subgraphs.push_back(std::move(graph));
  return m;
}

std::vector<std::uint8_t> pack(const fb::ModelT& m) {
  flatbuffers::FlatBufferBuilder builder;
  fb::FinishModelBuffer(builder, fb::Model::Pack(builder, &m));
  return {builder.GetBufferPointer(), builder.GetBufferPointer() + builder.GetSize()};
}

// The message read_tflite gives for the tiny model changed by `damage`.
std::string error_of(const std::function<void(fb::ModelT&)>& damage) {
  fb::ModelT m = tiny_model();
  damage(m);
  try {
    read_tflite(pack(m), "tiny.tflite");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TfliteReader, ReadsAndRunsATinyModel) {
  const Model model = read_tflite(pack(tiny_model()), "tiny.tflite");
  ASSERT_EQ(model.operations.size(), 1u);
  EXPECT_EQ(model.operations[0].type, OpType::conv_2d);
  EXPECT_EQ(model.operations[0].padding, Padding::valid);
  ReferenceInterpreter interpreter(model);
  const std::vector<float> in{1, 1, 2, 0, 0, 3, -1, 1};
  std::copy(in.begin(), in.end(), interpreter.input(0).begin());
  interpreter.run();
  const auto out = interpreter.output(0);
  EXPECT_EQ(std::vector<float>(out.begin(), out.end()), (std::vector<float>{3.5f, 2.5f, 6.5f, 1.5f}));
}

TEST(TfliteReader, RefusesTruncatedAndForeignBytes) {
  std::vector<std::uint8_t> bytes = pack(tiny_model());
  for (std::size_t size : {std::size_t{0}, std::size_t{7}, bytes.size() / 2, bytes.size() - 1}) {
    try {
      read_tflite(std::span(bytes).first(size), "cut.tflite");
      ADD_FAILURE() << "no error at " << size << " bytes";
    } catch (const InputError& e) {
      EXPECT_TRUE(std::string(e.what()).starts_with("cut.tflite: ")) << e.what();
    }
  }
  const std::string text = "not a model at all, just some text";
  EXPECT_THROW(read_tflite(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), "x.tflite"),
               InputError);
}

TEST(TfliteReader, NamesTheFault) {
  EXPECT_EQ(error_of([](fb::ModelT& m) { m.buffers[1]->data.resize(100); }),
            "tiny.tflite: tensor 1: buffer holds 100 bytes, shape [1, 1, 1, 2] needs 8");
  EXPECT_EQ(error_of([](fb::ModelT& m) { m.subgraphs[0]->tensors[1]->buffer = 9; }),
            "tiny.tflite: tensor 1: buffer 9 outside the 3 buffers");
  EXPECT_EQ(error_of([](fb::ModelT& m) { m.subgraphs[0]->operators[0]->inputs[0] = 12; }),
            "tiny.tflite: operator 0 (CONV_2D): input tensor 12 outside the 4 tensors");
  EXPECT_EQ(error_of([](fb::ModelT& m) { m.subgraphs[0]->operators[0]->opcode_index = 5; }),
            "tiny.tflite: operator 0: opcode 5 outside the 1 operator codes");
  EXPECT_EQ(error_of([](fb::ModelT& m) { m.subgraphs[0]->outputs = {7}; }),
            "tiny.tflite: graph output 7 outside the 4 tensors");
  EXPECT_EQ(error_of([](fb::ModelT& m) {
              m.subgraphs[0]->tensors[3]->shape = {1, 2, 2, 3};
            }),
            "tiny.tflite: operator 0 (CONV_2D): output [1, 2, 2, 3] should be [1, 2, 2, 1]");
  EXPECT_EQ(error_of([](fb::ModelT& m) {
              m.subgraphs[0]->tensors[0]->shape = {1, 2, 2, 3};
            }),
            "tiny.tflite: operator 0 (CONV_2D): filter [1, 1, 1, 2] needs 2 input channels, input has 3");
  EXPECT_EQ(error_of([](fb::ModelT& m) {
              m.subgraphs[0]->tensors[0]->shape = {1, -2, 2, 2};
            }),
            "tiny.tflite: tensor 0: shape [1, -2, 2, 2] has a dimension below 1");
  EXPECT_EQ(error_of([](fb::ModelT& m) { m.subgraphs[0]->tensors[1]->type = fb::TensorType::INT8; }),
            "tiny.tflite: tensor 1 (t1): type INT8 is not supported (FLOAT32, FLOAT16, INT32 are)");
  EXPECT_EQ(error_of([](fb::ModelT& m) { m.subgraphs[0]->inputs = {3}; }),
            "tiny.tflite: operator 0 (CONV_2D): input tensor 0 is read before it is written");
  EXPECT_EQ(error_of([](fb::ModelT& m) { m.subgraphs.clear(); }), "tiny.tflite: expected one subgraph, found 0");
}

TEST(TfliteReader, NamesAnUnsupportedOperator) {
  EXPECT_EQ(error_of([](fb::ModelT& m) {
              m.operator_codes[0]->builtin_code = static_cast<fb::BuiltinOperator>(18);
              m.operator_codes[0]->deprecated_builtin_code = 18;
            }),
            "tiny.tflite: operator 0 uses operator MUL (18), which is not supported");
  EXPECT_EQ(error_of([](fb::ModelT& m) {
              m.operator_codes[0]->builtin_code = static_cast<fb::BuiltinOperator>(32);
              m.operator_codes[0]->deprecated_builtin_code = 32;
              m.operator_codes[0]->custom_code = "Convolution2DTransposeBias";
            }),
            "tiny.tflite: operator 0 uses operator CUSTOM (32) \"Convolution2DTransposeBias\", which is not supported");
}

TEST(TfliteReader, MissingFile) { EXPECT_THROW(load_tflite("/nonexistent/model.tflite"), InputError); }

}  // namespace
}  // namespace marionette::nn
