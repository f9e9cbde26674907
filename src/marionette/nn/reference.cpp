#include "marionette/nn/reference.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace marionette::nn {
namespace {

using Floats = std::vector<float>;

float activate(float x, Activation a) {
  switch (a) {
    case Activation::none: return x;
    case Activation::relu: return std::max(x, 0.0f);
    case Activation::relu_n1_to_1: return std::clamp(x, -1.0f, 1.0f);
    case Activation::relu6: return std::clamp(x, 0.0f, 6.0f);
  }
  return x;
}

const Shape& shape_of(const Model& m, int tensor) { return m.tensors[tensor].shape; }
const Floats& floats(const std::vector<TensorData>& v, int tensor) { return std::get<Floats>(v[tensor]); }
const std::vector<std::int32_t>& ints(const std::vector<TensorData>& v, int tensor) {
  return std::get<std::vector<std::int32_t>>(v[tensor]);
}
Floats& output_floats(const Model& m, const Operation& op, std::vector<TensorData>& v) {
  Floats& out = v[op.outputs[0]].emplace<Floats>();
  out.assign(static_cast<std::size_t>(element_count(shape_of(m, op.outputs[0]))), 0.0f);
  return out;
}

// Convolutions: depthwise when `depthwise` (filter [1, KH, KW, C * M], output channel c * M + m reads input
// channel c), else filter [O, KH, KW, C]. Each output pixel's channels are summed together, tap by tap, so
// that the innermost loop runs over contiguous output channels (fast enough for the whole models in tests).
void convolution(const Model& m, const Operation& op, std::vector<TensorData>& v, bool depthwise) {
  const Shape& in = shape_of(m, op.inputs[0]);
  const Shape& fs = shape_of(m, op.inputs[1]);
  const Shape& out = shape_of(m, op.outputs[0]);
  const Floats& x = floats(v, op.inputs[0]);
  const Floats& w = floats(v, op.inputs[1]);
  const bool has_bias = op.inputs.size() > 2 && op.inputs[2] >= 0;
  const int kh = fs[1], kw = fs[2], ic = in[3], oc = out[3];
  const int multiplier = depthwise ? oc / ic : 1;
  // The filter as [KH, KW, C, O] (depthwise: [KH, KW, O] as stored).
  Floats filter(w.size());
  if (depthwise) {
    filter = w;
  } else {
    for (int o = 0; o < oc; ++o)
      for (int t = 0; t < kh * kw; ++t)
        for (int c = 0; c < ic; ++c)
          filter[(static_cast<std::size_t>(t) * ic + c) * oc + o] =
              w[(static_cast<std::size_t>(o) * kh * kw + t) * ic + c];
  }
  Floats& y = output_floats(m, op, v);
  const int pad_top = window_padding_before(in[1], kh, op.stride_h, op.dilation_h, op.padding);
  const int pad_left = window_padding_before(in[2], kw, op.stride_w, op.dilation_w, op.padding);
  Floats sum(static_cast<std::size_t>(oc));
  for (int n = 0; n < out[0]; ++n)
    for (int oy = 0; oy < out[1]; ++oy)
      for (int ox = 0; ox < out[2]; ++ox) {
        if (has_bias) {
          sum = floats(v, op.inputs[2]);
        } else {
          std::fill(sum.begin(), sum.end(), 0.0f);
        }
        for (int fy = 0; fy < kh; ++fy) {
          const int iy = oy * op.stride_h - pad_top + fy * op.dilation_h;
          if (iy < 0 || iy >= in[1]) continue;
          for (int fx = 0; fx < kw; ++fx) {
            const int ix = ox * op.stride_w - pad_left + fx * op.dilation_w;
            if (ix < 0 || ix >= in[2]) continue;
            const float* pixel = &x[((static_cast<std::size_t>(n) * in[1] + iy) * in[2] + ix) * ic];
            const std::size_t tap = static_cast<std::size_t>(fy) * kw + fx;
            if (depthwise) {
              const float* f = &filter[tap * oc];
              for (int o = 0; o < oc; ++o) sum[o] += pixel[o / multiplier] * f[o];
            } else {
              for (int c = 0; c < ic; ++c) {
                const float* f = &filter[(tap * ic + c) * oc];
                for (int o = 0; o < oc; ++o) sum[o] += pixel[c] * f[o];
              }
            }
          }
        }
        float* dst = &y[((static_cast<std::size_t>(n) * out[1] + oy) * out[2] + ox) * oc];
        for (int o = 0; o < oc; ++o) dst[o] = activate(sum[o], op.activation);
      }
}

void max_pool(const Model& m, const Operation& op, std::vector<TensorData>& v) {
  const Shape& in = shape_of(m, op.inputs[0]);
  const Shape& out = shape_of(m, op.outputs[0]);
  const Floats& x = floats(v, op.inputs[0]);
  Floats& y = output_floats(m, op, v);
  const int pad_top = window_padding_before(in[1], op.filter_h, op.stride_h, 1, op.padding);
  const int pad_left = window_padding_before(in[2], op.filter_w, op.stride_w, 1, op.padding);
  const int c_count = in[3];
  for (int n = 0; n < out[0]; ++n)
    for (int oy = 0; oy < out[1]; ++oy)
      for (int ox = 0; ox < out[2]; ++ox)
        for (int c = 0; c < c_count; ++c) {
          // The window clipped to the input: padding never wins, and a window far larger than the input
          // costs no more than the input.
          const int y0 = oy * op.stride_h - pad_top, x0 = ox * op.stride_w - pad_left;
          float best = -std::numeric_limits<float>::infinity();
          for (int iy = std::max(y0, 0); iy < std::min(y0 + op.filter_h, in[1]); ++iy)
            for (int ix = std::max(x0, 0); ix < std::min(x0 + op.filter_w, in[2]); ++ix)
              best = std::max(best, x[((static_cast<std::size_t>(n) * in[1] + iy) * in[2] + ix) * c_count + c]);
          y[((static_cast<std::size_t>(n) * out[1] + oy) * out[2] + ox) * c_count + c] = activate(best, op.activation);
        }
}

// Row-major strides of `shape` seen as `rank` dimensions (leading ones added), 0 where a dimension is 1, so
// that one index walks a broadcast operand.
std::vector<std::int64_t> broadcast_strides(const Shape& shape, std::size_t rank) {
  std::vector<std::int64_t> strides(rank, 0);
  std::int64_t step = 1;
  for (std::size_t i = 0; i < shape.size(); ++i) {
    const std::size_t d = shape.size() - 1 - i;
    strides[rank - 1 - i] = shape[d] == 1 ? 0 : step;
    step *= shape[d];
  }
  return strides;
}

void add(const Model& m, const Operation& op, std::vector<TensorData>& v) {
  const Shape& out = shape_of(m, op.outputs[0]);
  const auto sa = broadcast_strides(shape_of(m, op.inputs[0]), out.size());
  const auto sb = broadcast_strides(shape_of(m, op.inputs[1]), out.size());
  const Floats& a = floats(v, op.inputs[0]);
  const Floats& b = floats(v, op.inputs[1]);
  Floats& y = output_floats(m, op, v);
  std::vector<int> index(out.size(), 0);
  for (std::size_t k = 0; k < y.size(); ++k) {
    std::int64_t ia = 0, ib = 0;
    for (std::size_t d = 0; d < out.size(); ++d) ia += index[d] * sa[d], ib += index[d] * sb[d];
    y[k] = activate(a[ia] + b[ib], op.activation);
    for (std::size_t d = out.size(); d-- > 0;) {  // the next index, row-major
      if (++index[d] < out[d]) break;
      index[d] = 0;
    }
  }
}

void concatenation(const Model& m, const Operation& op, std::vector<TensorData>& v) {
  const Shape& out = shape_of(m, op.outputs[0]);
  const int rank = static_cast<int>(out.size());
  const std::size_t axis = static_cast<std::size_t>(op.axis < 0 ? op.axis + rank : op.axis);
  std::int64_t outer = 1, inner = 1;
  for (std::size_t d = 0; d < axis; ++d) outer *= out[d];
  for (std::size_t d = axis + 1; d < out.size(); ++d) inner *= out[d];
  Floats& y = output_floats(m, op, v);
  std::int64_t offset = 0;  // along the axis, in elements of one outer row
  for (int input : op.inputs) {
    const Floats& x = floats(v, input);
    const std::int64_t chunk = shape_of(m, input)[axis] * inner;
    for (std::int64_t o = 0; o < outer; ++o)
      for (std::int64_t i = 0; i < chunk; ++i)
        y[o * out[axis] * inner + offset + i] = activate(x[o * chunk + i], op.activation);
    offset += chunk;
  }
}

void depth_to_space(const Model& m, const Operation& op, std::vector<TensorData>& v) {
  const Shape& in = shape_of(m, op.inputs[0]);
  const Shape& out = shape_of(m, op.outputs[0]);
  const Floats& x = floats(v, op.inputs[0]);
  Floats& y = output_floats(m, op, v);
  const int b = op.block_size;
  for (int n = 0; n < out[0]; ++n)
    for (int oy = 0; oy < out[1]; ++oy)
      for (int ox = 0; ox < out[2]; ++ox)
        for (int c = 0; c < out[3]; ++c) {
          const int ic = ((oy % b) * b + ox % b) * out[3] + c;
          y[((static_cast<std::size_t>(n) * out[1] + oy) * out[2] + ox) * out[3] + c] =
              x[((static_cast<std::size_t>(n) * in[1] + oy / b) * in[2] + ox / b) * in[3] + ic];
        }
}

void pad(const Model& m, const Operation& op, std::vector<TensorData>& v) {
  const Shape& in = shape_of(m, op.inputs[0]);
  const Shape& out = shape_of(m, op.outputs[0]);
  const auto& p = ints(v, op.inputs[1]);
  const Floats& x = floats(v, op.inputs[0]);
  Floats& y = output_floats(m, op, v);
  std::vector<int> index(in.size(), 0);
  for (std::size_t k = 0; k < x.size(); ++k) {
    std::int64_t o = 0;
    for (std::size_t d = 0; d < in.size(); ++d) o = o * out[d] + index[d] + p[2 * d];
    y[o] = x[k];
    for (std::size_t d = in.size(); d-- > 0;) {
      if (++index[d] < in[d]) break;
      index[d] = 0;
    }
  }
}

// TFLite's sampling position along one axis: the source coordinate, its floor clamped to 0 and the next
// sample clamped to the last.
struct Sample {
  float position;
  int lower, upper;
};
Sample resize_sample(int out_index, int in_size, int out_size, const Operation& op) {
  const float scale = op.align_corners && out_size > 1
                          ? static_cast<float>(in_size - 1) / static_cast<float>(out_size - 1)
                          : static_cast<float>(in_size) / static_cast<float>(out_size);
  const float position = op.half_pixel_centers ? (static_cast<float>(out_index) + 0.5f) * scale - 0.5f
                                               : static_cast<float>(out_index) * scale;
  const int lower = std::max(static_cast<int>(std::floor(position)), 0);
  const int upper = std::min(static_cast<int>(std::ceil(position)), in_size - 1);
  return {position, std::min(lower, in_size - 1), upper};
}

void resize_bilinear(const Model& m, const Operation& op, std::vector<TensorData>& v) {
  const Shape& in = shape_of(m, op.inputs[0]);
  const Shape& out = shape_of(m, op.outputs[0]);
  const Floats& x = floats(v, op.inputs[0]);
  Floats& y = output_floats(m, op, v);
  const auto at = [&](int n, int iy, int ix, int c) {
    return x[((static_cast<std::size_t>(n) * in[1] + iy) * in[2] + ix) * in[3] + c];
  };
  for (int n = 0; n < out[0]; ++n)
    for (int oy = 0; oy < out[1]; ++oy) {
      const Sample sy = resize_sample(oy, in[1], out[1], op);
      const float dy = sy.position - static_cast<float>(sy.lower);
      for (int ox = 0; ox < out[2]; ++ox) {
        const Sample sx = resize_sample(ox, in[2], out[2], op);
        const float dx = sx.position - static_cast<float>(sx.lower);
        for (int c = 0; c < out[3]; ++c)
          y[((static_cast<std::size_t>(n) * out[1] + oy) * out[2] + ox) * out[3] + c] =
              at(n, sy.lower, sx.lower, c) * (1 - dy) * (1 - dx) + at(n, sy.upper, sx.lower, c) * dy * (1 - dx) +
              at(n, sy.lower, sx.upper, c) * (1 - dy) * dx + at(n, sy.upper, sx.upper, c) * dy * dx;
      }
    }
}

void densify(const Model& m, const Operation& op, std::vector<TensorData>& v) {
  const Tensor& t = m.tensors[op.inputs[0]];
  const std::vector<std::int64_t> positions = sparse_positions(t, m.name);
  std::visit(
      [&](const auto& stored) {
        using Vector = std::decay_t<decltype(stored)>;
        Vector dense(static_cast<std::size_t>(element_count(t.shape)), typename Vector::value_type{});
        for (std::size_t i = 0; i < positions.size(); ++i) dense[positions[i]] = stored[i];
        v[op.outputs[0]] = std::move(dense);
      },
      v[op.inputs[0]]);
}

}  // namespace

float half_to_float(std::uint16_t bits) {
  const std::uint32_t sign = (bits & 0x8000u) << 16;
  const std::uint32_t exponent = (bits >> 10) & 0x1fu;
  const std::uint32_t mantissa = bits & 0x3ffu;
  if (exponent == 0) {  // zero or subnormal: mantissa * 2^-24
    const float magnitude = std::ldexp(static_cast<float>(mantissa), -24);
    return sign ? -magnitude : magnitude;
  }
  const std::uint32_t e = exponent == 0x1f ? 0xffu : exponent + 112;  // infinity and NaN stay so
  return std::bit_cast<float>(sign | (e << 23) | (mantissa << 13));
}

void run_reference(const Model& m, const Operation& op, std::vector<TensorData>& v) {
  switch (op.type) {
    case OpType::add: return add(m, op, v);
    case OpType::concatenation: return concatenation(m, op, v);
    case OpType::conv_2d: return convolution(m, op, v, false);
    case OpType::densify: return densify(m, op, v);
    case OpType::depth_to_space: return depth_to_space(m, op, v);
    case OpType::depthwise_conv_2d: return convolution(m, op, v, true);
    case OpType::dequantize: {
      const auto& half = std::get<std::vector<std::uint16_t>>(v[op.inputs[0]]);
      Floats out(half.size());
      std::transform(half.begin(), half.end(), out.begin(), half_to_float);
      v[op.outputs[0]] = std::move(out);
      return;
    }
    case OpType::logistic: {
      const Floats& x = floats(v, op.inputs[0]);
      Floats out(x.size());
      std::transform(x.begin(), x.end(), out.begin(), [](float a) { return 1.0f / (1.0f + std::exp(-a)); });
      v[op.outputs[0]] = std::move(out);
      return;
    }
    case OpType::max_pool_2d: return max_pool(m, op, v);
    case OpType::pad: return pad(m, op, v);
    case OpType::reshape: v[op.outputs[0]] = floats(v, op.inputs[0]); return;
    case OpType::resize_bilinear: return resize_bilinear(m, op, v);
  }
}

ReferenceInterpreter::ReferenceInterpreter(Model model) : model_(std::move(model)) {
  check_model(model_);
  values_.resize(model_.tensors.size());
  for (std::size_t i = 0; i < model_.tensors.size(); ++i)
    if (model_.tensors[i].data) values_[i] = *model_.tensors[i].data;
  for (int i : model_.inputs) values_[i] = Floats(static_cast<std::size_t>(element_count(model_.tensors[i].shape)));
}

std::span<float> ReferenceInterpreter::input(std::size_t i) { return std::get<Floats>(values_[model_.inputs.at(i)]); }

void ReferenceInterpreter::run() {
  for (const Operation& op : model_.operations) run_reference(model_, op, values_);
}

std::span<const float> ReferenceInterpreter::output(std::size_t i) const {
  return std::get<Floats>(values_[model_.outputs.at(i)]);
}

}  // namespace marionette::nn
