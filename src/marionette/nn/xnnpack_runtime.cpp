#include "marionette/nn/xnnpack_runtime.hpp"

#include <fmt/format.h>
#include <pthreadpool.h>
#include <xnnpack.h>

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>

#include "marionette/io/input_error.hpp"
#include "marionette/nn/reference.hpp"

namespace marionette::nn {
namespace {

using Floats = std::vector<float>;
constexpr std::size_t kSlack = XNN_EXTRA_BYTES / sizeof(float);  // XNNPACK may read this far past an input

bool needs_plain_code(const Operation& op) {
  // XNNPACK of 2022 has no concatenation; DEQUANTIZE and DENSIFY of run-time values (never in the pose
  // models: they only ever read constants, folded at load) have no XNNPACK node either.
  return op.type == OpType::concatenation || op.type == OpType::dequantize || op.type == OpType::densify;
}

std::pair<float, float> output_range(Activation a) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  switch (a) {
    case Activation::none: return {-inf, inf};
    case Activation::relu: return {0.0f, inf};
    case Activation::relu_n1_to_1: return {-1.0f, 1.0f};
    case Activation::relu6: return {0.0f, 6.0f};
  }
  return {-inf, inf};
}

// SAME padding's split (before, after) along one axis; VALID's is none.
std::pair<std::uint32_t, std::uint32_t> window_padding(int input, int filter, int stride, int dilation, Padding p) {
  const int before = window_padding_before(input, filter, stride, dilation, p);
  if (p == Padding::valid) return {0, 0};
  const std::int64_t extent = (std::int64_t{filter} - 1) * dilation + 1;
  const std::int64_t total =
      (std::int64_t{window_output_size(input, filter, stride, dilation, p)} - 1) * stride + extent - input;
  return {static_cast<std::uint32_t>(before), static_cast<std::uint32_t>(std::max<std::int64_t>(total - before, 0))};
}

struct Step {
  bool xnnpack = false;
  std::vector<int> operations;
};

}  // namespace

struct XnnpackRuntime::Impl {
  Model model;
  std::vector<TensorData> values;  // constants (folded ones included), and the plain operations' work space
  std::vector<bool> constant;
  std::vector<Floats> buffers;      // each tensor passed between steps or out of the graph; never reallocated
  std::vector<Floats> zero_biases;  // for convolutions without one (XNNPACK of 2022 wants a bias)
  std::vector<Step> steps;
  std::vector<xnn_runtime_t> runtimes;  // one per XNNPACK step, in order
  std::vector<bool> computed;           // per graph output
  pthreadpool_t pool = nullptr;
  int folded = 0;

  ~Impl() {
    for (xnn_runtime_t r : runtimes) xnn_delete_runtime(r);
    if (pool) pthreadpool_destroy(pool);
  }

  void check(xnn_status status, std::size_t op, const char* what) const {
    if (status == xnn_status_success) return;
    if (status == xnn_status_out_of_memory) throw std::bad_alloc();
    throw InputError(fmt::format("{}: operator {} ({}): XNNPACK refuses its {} (status {})", model.name, op,
                                 op_name(model.operations[op].type), what, static_cast<int>(status)));
  }

  void build(std::vector<int> wanted, int threads);
  void define_segment(const Step& step, const std::vector<bool>& external, const std::vector<int>& producer_step,
                      int step_index);
};

void XnnpackRuntime::Impl::build(std::vector<int> wanted, int threads) {
  check_model(model);
  if (xnn_initialize(nullptr) != xnn_status_success)
    throw std::runtime_error("XNNPACK cannot run on this CPU (xnn_initialize failed)");
  const std::size_t count = model.tensors.size();
  if (wanted.empty())
    for (std::size_t i = 0; i < model.outputs.size(); ++i) wanted.push_back(static_cast<int>(i));
  computed.assign(model.outputs.size(), false);
  std::vector<bool> needed(count, false);
  for (int w : wanted) {
    if (w < 0 || static_cast<std::size_t>(w) >= model.outputs.size())
      throw std::invalid_argument(fmt::format("{}: no graph output {}", model.name, w));
    computed[w] = true;
    needed[model.outputs[w]] = true;
  }
  // Backwards: an operation is needed when one of its outputs is.
  std::vector<bool> op_needed(model.operations.size(), false);
  for (std::size_t k = model.operations.size(); k-- > 0;) {
    const Operation& op = model.operations[k];
    if (std::none_of(op.outputs.begin(), op.outputs.end(), [&](int t) { return needed[t]; })) continue;
    op_needed[k] = true;
    for (int t : op.inputs)
      if (t >= 0) needed[t] = true;
  }
  values.resize(count);
  constant.assign(count, false);
  for (std::size_t i = 0; i < count; ++i)
    if (model.tensors[i].data) values[i] = *model.tensors[i].data, constant[i] = true;
  // Fold constants once; the rest is scheduled.
  std::vector<int> live;
  for (std::size_t k = 0; k < model.operations.size(); ++k) {
    if (!op_needed[k]) continue;
    const Operation& op = model.operations[k];
    if (std::all_of(op.inputs.begin(), op.inputs.end(), [&](int t) { return t < 0 || constant[t]; })) {
      run_reference(model, op, values);
      for (int t : op.outputs) constant[t] = true;
      ++folded;
    } else {
      live.push_back(static_cast<int>(k));
    }
  }
  const auto on_xnnpack = [&](const Operation& op) {
    if (needs_plain_code(op)) return false;
    // XNNPACK's convolutions take static weights only.
    if (op.type == OpType::conv_2d || op.type == OpType::depthwise_conv_2d)
      for (std::size_t i = 1; i < op.inputs.size(); ++i)
        if (op.inputs[i] >= 0 && !constant[op.inputs[i]]) return false;
    return true;
  };
  // Alternate between the two kinds, each time taking every operation of the kind whose inputs are ready, so
  // that plain operations wait as long as they can and XNNPACK segments are as long as they can be.
  std::vector<bool> ready = constant;
  for (int t : model.inputs) ready[t] = true;
  std::vector<bool> scheduled(model.operations.size(), false);
  std::size_t done = 0;
  int idle_rounds = 0;
  for (bool kind = true; done < live.size(); kind = !kind) {
    const std::size_t before = done;
    Step step{kind, {}};
    for (int k : live) {
      const Operation& op = model.operations[k];
      if (scheduled[k] || on_xnnpack(op) != kind) continue;
      if (!std::all_of(op.inputs.begin(), op.inputs.end(), [&](int t) { return t < 0 || ready[t]; })) continue;
      if (kind) {
        step.operations.push_back(k);
      } else {
        steps.push_back({false, {k}});  // plain operations one step each
      }
      scheduled[k] = true, ++done;
      for (int t : op.outputs) ready[t] = true;
    }
    if (kind && !step.operations.empty()) steps.push_back(std::move(step));
    // check_model's order guarantees progress every two rounds: one of the kinds always has a ready operation.
    idle_rounds = done == before ? idle_rounds + 1 : 0;
    if (idle_rounds == 2) throw std::logic_error("operations that never become ready");
  }
  // Tensors that cross steps, and the graph's inputs and outputs, live in buffers of their own.
  std::vector<int> producer_step(count, -1);
  for (std::size_t s = 0; s < steps.size(); ++s)
    for (int k : steps[s].operations)
      for (int t : model.operations[k].outputs) producer_step[t] = static_cast<int>(s);
  std::vector<bool> external(count, false);
  for (int t : model.inputs) external[t] = true;
  for (std::size_t i = 0; i < model.outputs.size(); ++i)
    if (computed[i] && !constant[model.outputs[i]]) external[model.outputs[i]] = true;
  for (std::size_t s = 0; s < steps.size(); ++s)
    for (int k : steps[s].operations)
      for (int t : model.operations[k].inputs)
        if (t >= 0 && !constant[t] && producer_step[t] != static_cast<int>(s)) external[t] = true;
  for (std::size_t s = 0; s < steps.size(); ++s)
    if (!steps[s].xnnpack)
      for (int t : model.operations[steps[s].operations[0]].outputs) external[t] = true;
  buffers.resize(count);
  for (std::size_t t = 0; t < count; ++t)
    if (external[t]) buffers[t].assign(static_cast<std::size_t>(element_count(model.tensors[t].shape)) + kSlack, 0.0f);
  if (threads > 1) {
    pool = pthreadpool_create(static_cast<std::size_t>(threads));
    if (!pool) throw std::runtime_error("cannot create a thread pool");
  }
  for (std::size_t s = 0; s < steps.size(); ++s)
    if (steps[s].xnnpack) define_segment(steps[s], external, producer_step, static_cast<int>(s));
}

void XnnpackRuntime::Impl::define_segment(const Step& step, const std::vector<bool>& external,
                                          const std::vector<int>& producer_step, int step_index) {
  // The segment's external values: what it reads from other steps or the graph, and what it writes for them.
  std::vector<int> io;
  std::vector<std::uint32_t> flags(model.tensors.size(), 0);
  for (int k : step.operations) {
    const Operation& op = model.operations[k];
    for (int t : op.inputs)
      if (t >= 0 && external[t] && producer_step[t] != step_index) flags[t] |= XNN_VALUE_FLAG_EXTERNAL_INPUT;
    for (int t : op.outputs)
      if (external[t]) flags[t] |= XNN_VALUE_FLAG_EXTERNAL_OUTPUT;
  }
  for (std::size_t t = 0; t < flags.size(); ++t)
    if (flags[t]) io.push_back(static_cast<int>(t));
  xnn_subgraph_t subgraph = nullptr;
  if (xnn_create_subgraph(static_cast<std::uint32_t>(io.size()), 0, &subgraph) != xnn_status_success)
    throw std::bad_alloc();
  const std::unique_ptr<xnn_subgraph, decltype(&xnn_delete_subgraph)> owner(subgraph, xnn_delete_subgraph);
  std::vector<std::uint32_t> id(model.tensors.size(), XNN_INVALID_VALUE_ID);
  for (std::size_t e = 0; e < io.size(); ++e) id[io[e]] = static_cast<std::uint32_t>(e);
  std::vector<bool> defined(model.tensors.size(), false);
  const auto value = [&](int t, std::size_t op) {
    if (defined[t]) return id[t];
    std::array<std::size_t, XNN_MAX_TENSOR_DIMS> dims{};
    const Shape& shape = model.tensors[t].shape;
    if (shape.size() > XNN_MAX_TENSOR_DIMS) check(xnn_status_unsupported_parameter, op, "rank");
    std::copy(shape.begin(), shape.end(), dims.begin());
    const void* data = constant[t] ? std::get<Floats>(values[t]).data() : nullptr;
    check(
        xnn_define_tensor_value(subgraph, xnn_datatype_fp32, shape.size(), dims.data(), data, id[t], flags[t], &id[t]),
        op, "tensor");
    defined[t] = true;
    return id[t];
  };
  for (int k : step.operations) {
    const Operation& op = model.operations[k];
    const std::size_t ko = static_cast<std::size_t>(k);
    const auto [lo, hi] = output_range(op.activation);
    const std::uint32_t in = value(op.inputs[0], ko);
    const std::uint32_t out = value(op.outputs[0], ko);
    const Shape& in_shape = model.tensors[op.inputs[0]].shape;
    switch (op.type) {
      case OpType::add:
        check(xnn_define_add2(subgraph, lo, hi, in, value(op.inputs[1], ko), out, 0), ko, "node");
        break;
      case OpType::conv_2d:
      case OpType::depthwise_conv_2d: {
        const Shape& f = model.tensors[op.inputs[1]].shape;
        const bool depthwise = op.type == OpType::depthwise_conv_2d;
        const int out_channels = depthwise ? f[3] : f[0];
        std::uint32_t bias;
        if (op.inputs.size() > 2 && op.inputs[2] >= 0) {
          bias = value(op.inputs[2], ko);
        } else {
          const Floats& zeros = zero_biases.emplace_back(static_cast<std::size_t>(out_channels), 0.0f);
          const std::size_t dims[1] = {zeros.size()};
          check(xnn_define_tensor_value(subgraph, xnn_datatype_fp32, 1, dims, zeros.data(), XNN_INVALID_VALUE_ID, 0,
                                        &bias),
                ko, "bias");
        }
        const auto [top, bottom] = window_padding(in_shape[1], f[1], op.stride_h, op.dilation_h, op.padding);
        const auto [left, right] = window_padding(in_shape[2], f[2], op.stride_w, op.dilation_w, op.padding);
        const auto u = [](int x) { return static_cast<std::uint32_t>(x); };
        const std::uint32_t filter = value(op.inputs[1], ko);
        if (depthwise) {
          check(xnn_define_depthwise_convolution_2d(
                    subgraph, top, right, bottom, left, u(f[1]), u(f[2]), u(op.stride_h), u(op.stride_w),
                    u(op.dilation_h), u(op.dilation_w), u(out_channels / in_shape[3]),
                    static_cast<std::size_t>(in_shape[3]), lo, hi, in, filter, bias, out, 0),
                ko, "node");
        } else {
          check(xnn_define_convolution_2d(subgraph, top, right, bottom, left, u(f[1]), u(f[2]), u(op.stride_h),
                                          u(op.stride_w), u(op.dilation_h), u(op.dilation_w), 1,
                                          static_cast<std::size_t>(in_shape[3]), static_cast<std::size_t>(out_channels),
                                          lo, hi, in, filter, bias, out, 0),
                ko, "node");
        }
        break;
      }
      case OpType::max_pool_2d: {
        const auto [top, bottom] = window_padding(in_shape[1], op.filter_h, op.stride_h, 1, op.padding);
        const auto [left, right] = window_padding(in_shape[2], op.filter_w, op.stride_w, 1, op.padding);
        check(
            xnn_define_max_pooling_2d(subgraph, top, right, bottom, left, static_cast<std::uint32_t>(op.filter_h),
                                      static_cast<std::uint32_t>(op.filter_w), static_cast<std::uint32_t>(op.stride_h),
                                      static_cast<std::uint32_t>(op.stride_w), 1, 1, lo, hi, in, out, 0),
            ko, "node");
        break;
      }
      case OpType::pad: {
        const auto& p = std::get<std::vector<std::int32_t>>(values[op.inputs[1]]);
        std::array<std::size_t, XNN_MAX_TENSOR_DIMS> before{}, after{};
        for (std::size_t d = 0; d < in_shape.size(); ++d)
          before[d] = static_cast<std::size_t>(p[2 * d]), after[d] = static_cast<std::size_t>(p[2 * d + 1]);
        check(xnn_define_static_constant_pad(subgraph, before.data(), after.data(), 0.0f, in, out, 0), ko, "node");
        break;
      }
      case OpType::reshape: {
        const Shape& s = model.tensors[op.outputs[0]].shape;
        std::array<std::size_t, XNN_MAX_TENSOR_DIMS> dims{};
        std::copy(s.begin(), s.end(), dims.begin());
        check(xnn_define_static_reshape(subgraph, s.size(), dims.data(), in, out, 0), ko, "node");
        break;
      }
      case OpType::resize_bilinear: {
        const Shape& s = model.tensors[op.outputs[0]].shape;
        const std::uint32_t mode = op.align_corners        ? XNN_FLAG_ALIGN_CORNERS
                                   : op.half_pixel_centers ? 0
                                                           : XNN_FLAG_TENSORFLOW_LEGACY_MODE;
        check(xnn_define_static_resize_bilinear_2d(subgraph, static_cast<std::size_t>(s[1]),
                                                   static_cast<std::size_t>(s[2]), in, out, mode),
              ko, "node");
        break;
      }
      case OpType::logistic: check(xnn_define_sigmoid(subgraph, in, out, 0), ko, "node"); break;
      case OpType::depth_to_space:
        check(xnn_define_depth_to_space(subgraph, in, out, static_cast<std::uint32_t>(op.block_size), 0), ko, "node");
        break;
      case OpType::concatenation:
      case OpType::densify:
      case OpType::dequantize: throw std::logic_error("plain operation scheduled on XNNPACK");
    }
  }
  xnn_runtime_t runtime = nullptr;
  // Workers sleep between runs instead of spinning: a video's decoding and the fitting share the cores.
  check(xnn_create_runtime_v2(subgraph, pool, XNN_FLAG_YIELD_WORKERS, &runtime),
        static_cast<std::size_t>(step.operations.front()), "segment");
  runtimes.push_back(runtime);
  std::vector<xnn_external_value> bindings;
  for (std::size_t e = 0; e < io.size(); ++e)
    bindings.push_back({static_cast<std::uint32_t>(e), buffers[io[e]].data()});
  check(xnn_setup_runtime(runtime, bindings.size(), bindings.data()), static_cast<std::size_t>(step.operations.front()),
        "segment's buffers");
}

XnnpackRuntime::XnnpackRuntime(Model model, int threads, std::vector<int> outputs) : impl_(std::make_unique<Impl>()) {
  impl_->model = std::move(model);
  impl_->build(std::move(outputs), threads);
}
XnnpackRuntime::~XnnpackRuntime() = default;
XnnpackRuntime::XnnpackRuntime(XnnpackRuntime&&) noexcept = default;
XnnpackRuntime& XnnpackRuntime::operator=(XnnpackRuntime&&) noexcept = default;

const Model& XnnpackRuntime::model() const { return impl_->model; }

std::span<float> XnnpackRuntime::input(std::size_t i) {
  const int t = impl_->model.inputs.at(i);
  return std::span<float>(impl_->buffers[t]).first(impl_->buffers[t].size() - kSlack);
}

void XnnpackRuntime::run() {
  Impl& m = *impl_;
  std::size_t next_runtime = 0;
  for (const Step& step : m.steps) {
    if (step.xnnpack) {
      if (xnn_invoke_runtime(m.runtimes[next_runtime++]) != xnn_status_success)
        throw std::runtime_error(fmt::format("{}: XNNPACK failed to run", m.model.name));
      continue;
    }
    // A plain operation reads copies of its run-time inputs, and its output goes back to its buffer.
    const Operation& op = m.model.operations[step.operations[0]];
    for (int t : op.inputs)
      if (t >= 0 && !m.constant[t]) m.values[t] = Floats(m.buffers[t].begin(), m.buffers[t].end() - kSlack);
    run_reference(m.model, op, m.values);
    const Floats& result = std::get<Floats>(m.values[op.outputs[0]]);
    std::copy(result.begin(), result.end(), m.buffers[op.outputs[0]].begin());
  }
}

std::span<const float> XnnpackRuntime::output(std::size_t i) const {
  if (!impl_->computed.at(i))
    throw std::logic_error(fmt::format("{}: output {} was not asked for", impl_->model.name, i));
  const int t = impl_->model.outputs[i];
  if (impl_->constant[t]) return std::get<Floats>(impl_->values[t]);
  return std::span<const float>(impl_->buffers[t]).first(impl_->buffers[t].size() - kSlack);
}

int XnnpackRuntime::xnnpack_segments() const { return static_cast<int>(impl_->runtimes.size()); }
int XnnpackRuntime::plain_operations() const {
  return static_cast<int>(
      std::count_if(impl_->steps.begin(), impl_->steps.end(), [](const Step& s) { return !s.xnnpack; }));
}
int XnnpackRuntime::folded_operations() const { return impl_->folded; }

}  // namespace marionette::nn
