#include "marionette/nn/model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <limits>

#include "marionette/io/input_error.hpp"

namespace marionette::nn {
namespace {

// The most elements one tensor may hold (1 GiB of floats): a hostile shape gets an error, not an allocation.
constexpr std::int64_t kMaxElements = std::int64_t{1} << 28;

const char* type_name(DataType type) {
  switch (type) {
    case DataType::float32: return "FLOAT32";
    case DataType::float16: return "FLOAT16";
    case DataType::int32: return "INT32";
  }
  return "?";
}

std::size_t data_size(const TensorData& data) {
  return std::visit([](const auto& v) { return v.size(); }, data);
}

// The checks of one operation; `fail` throws with the operation named.
class OperationCheck {
 public:
  OperationCheck(const Model& model, const Operation& op, std::size_t index)
      : model_(model), op_(op), where_(fmt::format("{}: operator {} ({})", model.name, index, op_name(op.type))) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError(fmt::format("{}: {}", where_, what)); }

  void arity(std::size_t min_inputs, std::size_t max_inputs, std::size_t outputs) const {
    if (op_.inputs.size() < min_inputs || op_.inputs.size() > max_inputs)
      fail(min_inputs == max_inputs
               ? fmt::format("expected {} inputs, found {}", min_inputs, op_.inputs.size())
               : fmt::format("expected {} to {} inputs, found {}", min_inputs, max_inputs, op_.inputs.size()));
    if (op_.outputs.size() != outputs) fail(fmt::format("expected {} outputs, found {}", outputs, op_.outputs.size()));
  }
  bool present(std::size_t input) const { return input < op_.inputs.size() && op_.inputs[input] >= 0; }
  // Input i of any type; an absent one (-1) fails.
  const Tensor& present_input(std::size_t i) const {
    if (!present(i)) fail(fmt::format("input {} is missing", i));
    return model_.tensors[op_.inputs[i]];
  }
  const Tensor& input(std::size_t i, DataType type) const {
    const Tensor& t = present_input(i);
    if (t.type != type) fail(fmt::format("input {}: expected {}, found {}", i, type_name(type), type_name(t.type)));
    if (t.sparsity && op_.type != OpType::densify) fail(fmt::format("input {} is sparse", i));
    return t;
  }
  const Tensor& input_rank(std::size_t i, DataType type, std::size_t rank) const {
    const Tensor& t = input(i, type);
    if (t.shape.size() != rank)
      fail(fmt::format("input {}: expected rank {}, found {}", i, rank, format_shape(t.shape)));
    return t;
  }
  const Tensor& constant(std::size_t i, DataType type) const {
    const Tensor& t = input(i, type);
    if (!t.data) fail(fmt::format("input {} must be a constant", i));
    return t;
  }
  void output(const Shape& expected, DataType type = DataType::float32) const {
    const Tensor& t = model_.tensors[op_.outputs[0]];
    if (t.type != type) fail(fmt::format("output: expected {}, found {}", type_name(type), type_name(t.type)));
    if (t.shape != expected) fail(fmt::format("output {} should be {}", format_shape(t.shape), format_shape(expected)));
  }
  void positive(int value, const char* what) const {
    if (value < 1) fail(fmt::format("{} must be at least 1, found {}", what, value));
  }

 private:
  const Model& model_;
  const Operation& op_;
  std::string where_;
};

void check_window(const OperationCheck& c, const Operation& op, int kernel_h, int kernel_w, const Shape& in,
                  int out_channels) {
  c.positive(op.stride_h, "stride_h");
  c.positive(op.stride_w, "stride_w");
  c.positive(op.dilation_h, "dilation_h");
  c.positive(op.dilation_w, "dilation_w");
  c.positive(kernel_h, "the window's height");
  c.positive(kernel_w, "the window's width");
  // Bounds far above any real model's, so that the runtimes' pixel arithmetic stays within int.
  constexpr std::int64_t kMaxWindow = 1 << 20;
  for (const auto& [value, what] : {std::pair{std::int64_t{op.stride_h}, "stride_h"},
                                    {op.stride_w, "stride_w"},
                                    {(std::int64_t{kernel_h} - 1) * op.dilation_h + 1, "the dilated window's height"},
                                    {(std::int64_t{kernel_w} - 1) * op.dilation_w + 1, "the dilated window's width"}})
    if (value > kMaxWindow) c.fail(fmt::format("{} {} is above {}", what, value, kMaxWindow));
  const int out_h = window_output_size(in[1], kernel_h, op.stride_h, op.dilation_h, op.padding);
  const int out_w = window_output_size(in[2], kernel_w, op.stride_w, op.dilation_w, op.padding);
  if (out_h < 1 || out_w < 1) c.fail(fmt::format("the window is larger than the input {}", format_shape(in)));
  c.output({in[0], out_h, out_w, out_channels});
}

void check_operation(const Model& model, const Operation& op, std::size_t index) {
  const OperationCheck c(model, op, index);
  switch (op.type) {
    case OpType::add: {
      c.arity(2, 2, 1);
      const Shape& a = c.input(0, DataType::float32).shape;
      const Shape& b = c.input(1, DataType::float32).shape;
      // NumPy broadcasting: align the trailing dimensions; each pair equal or one of them 1.
      Shape out(std::max(a.size(), b.size()));
      for (std::size_t i = 0; i < out.size(); ++i) {
        const int da = i < a.size() ? a[a.size() - 1 - i] : 1;
        const int db = i < b.size() ? b[b.size() - 1 - i] : 1;
        if (da != db && da != 1 && db != 1)
          c.fail(fmt::format("shapes {} and {} do not broadcast", format_shape(a), format_shape(b)));
        out[out.size() - 1 - i] = std::max(da, db);
      }
      c.output(out);
      return;
    }
    case OpType::concatenation: {
      c.arity(1, 1 << 16, 1);
      Shape out = c.input(0, DataType::float32).shape;
      const int rank = static_cast<int>(out.size());
      if (op.axis < -rank || op.axis >= rank) c.fail(fmt::format("axis {} outside rank {}", op.axis, rank));
      const std::size_t axis = static_cast<std::size_t>(op.axis < 0 ? op.axis + rank : op.axis);
      for (std::size_t i = 1; i < op.inputs.size(); ++i) {
        const Shape& s = c.input(i, DataType::float32).shape;
        bool fits = s.size() == out.size();
        for (std::size_t d = 0; fits && d < s.size(); ++d) fits = d == axis || s[d] == out[d];
        if (!fits) c.fail(fmt::format("input {} {} does not fit {}", i, format_shape(s), format_shape(out)));
        out[axis] += s[axis];
      }
      c.output(out);
      return;
    }
    case OpType::conv_2d:
    case OpType::depthwise_conv_2d: {
      c.arity(2, 3, 1);
      const Shape& in = c.input_rank(0, DataType::float32, 4).shape;
      const Shape& filter = c.input_rank(1, DataType::float32, 4).shape;
      const int out_channels = filter[op.type == OpType::conv_2d ? 0 : 3];
      if (op.type == OpType::conv_2d) {
        if (filter[3] != in[3])
          c.fail(
              fmt::format("filter {} needs {} input channels, input has {}", format_shape(filter), filter[3], in[3]));
      } else if (filter[0] != 1 || out_channels % in[3] != 0) {
        c.fail(fmt::format("filter {} does not fit the input's {} channels", format_shape(filter), in[3]));
      }
      if (c.present(2) && c.input(2, DataType::float32).shape != Shape{out_channels})
        c.fail(fmt::format("bias {} should be [{}]", format_shape(c.input(2, DataType::float32).shape), out_channels));
      check_window(c, op, filter[1], filter[2], in, out_channels);
      return;
    }
    case OpType::max_pool_2d: {
      c.arity(1, 1, 1);
      const Shape& in = c.input_rank(0, DataType::float32, 4).shape;
      if (op.dilation_h != 1 || op.dilation_w != 1) c.fail("pooling has no dilation");
      // XNNPACK keeps a pointer per window cell and output pixel: a hostile window would ask for terabytes.
      if (std::int64_t{op.filter_h} * op.filter_w > (1 << 16))
        c.fail(fmt::format("pooling window {}x{} is above 65536 cells", op.filter_h, op.filter_w));
      check_window(c, op, op.filter_h, op.filter_w, in, in[3]);
      return;
    }
    case OpType::densify: {
      c.arity(1, 1, 1);
      const Tensor& in = c.present_input(0);  // FLOAT32 or FLOAT16, so input() cannot check its type
      if (in.type == DataType::int32) c.fail("expected a FLOAT32 or FLOAT16 input, found INT32");
      c.constant(0, in.type);
      if (!in.sparsity) c.fail("input 0 is not sparse");
      c.output(in.shape, in.type);
      return;
    }
    case OpType::depth_to_space: {
      c.arity(1, 1, 1);
      const Shape& in = c.input_rank(0, DataType::float32, 4).shape;
      c.positive(op.block_size, "block_size");
      const std::int64_t b = op.block_size;
      if (b * b > in[3] || in[3] % (b * b) != 0)
        c.fail(fmt::format("{} channels do not divide into blocks of {}x{}", in[3], b, b));
      if (in[1] * b > std::numeric_limits<int>::max() || in[2] * b > std::numeric_limits<int>::max())
        c.fail("the output is too large");
      c.output({in[0], static_cast<int>(in[1] * b), static_cast<int>(in[2] * b), static_cast<int>(in[3] / (b * b))});
      return;
    }
    case OpType::dequantize:
      c.arity(1, 1, 1);
      c.output(c.input(0, DataType::float16).shape);
      return;
    case OpType::logistic:
      c.arity(1, 1, 1);
      c.output(c.input(0, DataType::float32).shape);
      return;
    case OpType::pad: {
      c.arity(2, 2, 1);
      const Shape& in = c.input(0, DataType::float32).shape;
      const Tensor& paddings = c.constant(1, DataType::int32);
      if (paddings.shape != Shape{static_cast<int>(in.size()), 2})
        c.fail(fmt::format("paddings {} should be [{}, 2]", format_shape(paddings.shape), in.size()));
      const auto& p = std::get<std::vector<std::int32_t>>(*paddings.data);
      Shape out = in;
      for (std::size_t d = 0; d < in.size(); ++d) {
        if (p[2 * d] < 0 || p[2 * d + 1] < 0 || p[2 * d] > kMaxElements || p[2 * d + 1] > kMaxElements)
          c.fail(fmt::format("padding {}, {} out of range", p[2 * d], p[2 * d + 1]));
        out[d] += p[2 * d] + p[2 * d + 1];
      }
      c.output(out);
      return;
    }
    case OpType::reshape: {
      c.arity(1, 2, 1);
      const Shape& in = c.input(0, DataType::float32).shape;
      const Shape& out = model.tensors[op.outputs[0]].shape;
      if (element_count(in) != element_count(out))
        c.fail(fmt::format("cannot reshape {} to {}", format_shape(in), format_shape(out)));
      c.output(out);
      return;
    }
    case OpType::resize_bilinear: {
      c.arity(2, 2, 1);
      const Shape& in = c.input_rank(0, DataType::float32, 4).shape;
      const Tensor& size = c.constant(1, DataType::int32);
      if (size.shape != Shape{2}) c.fail(fmt::format("size {} should be [2]", format_shape(size.shape)));
      const auto& hw = std::get<std::vector<std::int32_t>>(*size.data);
      c.positive(hw[0], "the height");
      c.positive(hw[1], "the width");
      if (op.align_corners && op.half_pixel_centers) c.fail("align_corners and half_pixel_centers exclude each other");
      c.output({in[0], hw[0], hw[1], in[3]});
      return;
    }
  }
  c.fail("unknown operator");
}

}  // namespace

std::string_view op_name(OpType type) {
  switch (type) {
    case OpType::add: return "ADD";
    case OpType::concatenation: return "CONCATENATION";
    case OpType::conv_2d: return "CONV_2D";
    case OpType::densify: return "DENSIFY";
    case OpType::depth_to_space: return "DEPTH_TO_SPACE";
    case OpType::depthwise_conv_2d: return "DEPTHWISE_CONV_2D";
    case OpType::dequantize: return "DEQUANTIZE";
    case OpType::logistic: return "LOGISTIC";
    case OpType::max_pool_2d: return "MAX_POOL_2D";
    case OpType::pad: return "PAD";
    case OpType::reshape: return "RESHAPE";
    case OpType::resize_bilinear: return "RESIZE_BILINEAR";
  }
  return "?";
}

std::int64_t element_count(const Shape& shape) {
  std::int64_t n = 1;
  for (int d : shape) n *= d;
  return n;
}

std::string format_shape(const Shape& shape) { return fmt::format("[{}]", fmt::join(shape, ", ")); }

int window_output_size(int input, int filter, int stride, int dilation, Padding padding) {
  const std::int64_t extent = (std::int64_t{filter} - 1) * dilation + 1;
  const std::int64_t out =
      padding == Padding::same ? (std::int64_t{input} + stride - 1) / stride : (input - extent + stride) / stride;
  return static_cast<int>(std::clamp<std::int64_t>(out, 0, std::numeric_limits<int>::max()));
}

int window_padding_before(int input, int filter, int stride, int dilation, Padding padding) {
  if (padding == Padding::valid) return 0;
  const std::int64_t extent = (std::int64_t{filter} - 1) * dilation + 1;
  const std::int64_t out = window_output_size(input, filter, stride, dilation, padding);
  return static_cast<int>(std::max<std::int64_t>((out - 1) * stride + extent - input, 0) / 2);
}

std::vector<std::int64_t> sparse_positions(const Tensor& tensor, const std::string& where) {
  const auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}: {}", where, what)); };
  const Sparsity& s = *tensor.sparsity;
  const std::size_t rank = tensor.shape.size();
  if (s.traversal_order.size() != rank || s.dimensions.size() != rank)
    fail(
        fmt::format("sparsity: {} dimensions in traversal order, {} described, the shape has {} (block sparsity is "
                    "not supported)",
                    s.traversal_order.size(), s.dimensions.size(), rank));
  std::vector<std::int64_t> stride(rank, 1);
  for (std::size_t d = rank; d-- > 1;) stride[d - 1] = stride[d] * tensor.shape[d];
  std::vector<bool> seen(rank, false);
  for (int d : s.traversal_order) {
    if (d < 0 || static_cast<std::size_t>(d) >= rank || seen[d])
      fail(fmt::format("sparsity: traversal order [{}] is no permutation", fmt::join(s.traversal_order, ", ")));
    seen[d] = true;
  }
  // Level by level: the flat positions of the entries reached so far, each level multiplying or compressing them.
  std::vector<std::int64_t> positions{0};
  for (std::size_t level = 0; level < rank; ++level) {
    const SparseDimension& dim = s.dimensions[level];
    const int extent = tensor.shape[s.traversal_order[level]];
    const std::int64_t step = stride[s.traversal_order[level]];
    std::vector<std::int64_t> next;
    if (dim.dense) {
      if (dim.dense_size != extent)
        fail(fmt::format("sparsity: dimension {} has dense size {}, the shape says {}", level, dim.dense_size, extent));
      if (static_cast<std::int64_t>(positions.size()) * extent > kMaxElements) fail("sparsity: too many entries");
      next.reserve(positions.size() * extent);
      for (std::int64_t p : positions)
        for (int i = 0; i < extent; ++i) next.push_back(p + i * step);
    } else {
      if (dim.segments.size() != positions.size() + 1)
        fail(fmt::format("sparsity: dimension {} has {} segments, expected {}", level, dim.segments.size(),
                         positions.size() + 1));
      if (dim.segments.front() != 0 || static_cast<std::size_t>(dim.segments.back()) != dim.indices.size())
        fail(fmt::format("sparsity: dimension {}'s segments do not span its {} indices", level, dim.indices.size()));
      for (std::size_t r = 0; r + 1 < dim.segments.size(); ++r)
        if (dim.segments[r] > dim.segments[r + 1])
          fail(fmt::format("sparsity: dimension {}'s segments decrease at {}", level, r));
      next.reserve(dim.indices.size());
      for (std::size_t r = 0; r < positions.size(); ++r) {
        for (int k = dim.segments[r]; k < dim.segments[r + 1]; ++k) {
          const int i = dim.indices[k];
          if (i < 0 || i >= extent)
            fail(fmt::format("sparsity: dimension {}: index {} outside 0..{}", level, i, extent - 1));
          next.push_back(positions[r] + i * step);
        }
      }
    }
    positions = std::move(next);
  }
  const std::size_t stored = tensor.data ? data_size(*tensor.data) : 0;
  if (positions.size() != stored)
    fail(fmt::format("sparsity: the index arrays address {} values, the buffer holds {}", positions.size(), stored));
  return positions;
}

void check_model(const Model& model) {
  const auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}: {}", model.name, what)); };
  const int count = static_cast<int>(model.tensors.size());
  for (int i = 0; i < count; ++i) {
    const Tensor& t = model.tensors[i];
    std::int64_t n = 1;
    for (int d : t.shape) {
      if (d < 1) fail(fmt::format("tensor {}: shape {} has a dimension below 1", i, format_shape(t.shape)));
      n *= d;
      if (n > kMaxElements) fail(fmt::format("tensor {}: shape {} is too large", i, format_shape(t.shape)));
    }
    if (t.data && static_cast<std::size_t>(t.data->index()) != static_cast<std::size_t>(t.type))
      fail(fmt::format("tensor {}: its data is not {}", i, type_name(t.type)));
    if (t.sparsity) {
      if (!t.data) fail(fmt::format("tensor {}: sparse but not a constant", i));
      sparse_positions(t, fmt::format("{}: tensor {}", model.name, i));
    } else if (t.data && static_cast<std::int64_t>(data_size(*t.data)) != n) {
      fail(fmt::format("tensor {}: buffer holds {} values, shape {} needs {}", i, data_size(*t.data),
                       format_shape(t.shape), n));
    }
  }
  // Tensors that hold values before the first operation runs: constants and the graph's inputs.
  std::vector<bool> ready(count, false), written(count, false);
  for (int i = 0; i < count; ++i) ready[i] = model.tensors[i].data.has_value();
  for (int i : model.inputs) {
    if (i < 0 || i >= count) fail(fmt::format("graph input {} outside the {} tensors", i, count));
    if (model.tensors[i].data) fail(fmt::format("graph input {} is a constant", i));
    if (model.tensors[i].type != DataType::float32) fail(fmt::format("graph input {} is not FLOAT32", i));
    ready[i] = written[i] = true;
  }
  for (std::size_t k = 0; k < model.operations.size(); ++k) {
    const Operation& op = model.operations[k];
    const auto where = [&] { return fmt::format("operator {} ({})", k, op_name(op.type)); };
    for (int i : op.inputs) {
      if (i == -1) continue;
      if (i < 0 || i >= count) fail(fmt::format("{}: input tensor {} outside the {} tensors", where(), i, count));
      if (!ready[i]) fail(fmt::format("{}: input tensor {} is read before it is written", where(), i));
    }
    for (int i : op.outputs) {
      if (i < 0 || i >= count) fail(fmt::format("{}: output tensor {} outside the {} tensors", where(), i, count));
      if (model.tensors[i].data) fail(fmt::format("{}: output tensor {} is a constant", where(), i));
      if (written[i]) fail(fmt::format("{}: output tensor {} is written twice", where(), i));
      written[i] = true;
    }
    check_operation(model, op, k);
    for (int i : op.outputs) ready[i] = true;
  }
  for (int i : model.outputs) {
    if (i < 0 || i >= count) fail(fmt::format("graph output {} outside the {} tensors", i, count));
    if (!ready[i]) fail(fmt::format("graph output {} is never written", i));
    if (model.tensors[i].type != DataType::float32) fail(fmt::format("graph output {} is not FLOAT32", i));
  }
}

}  // namespace marionette::nn
