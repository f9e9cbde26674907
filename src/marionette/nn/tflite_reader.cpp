#include "marionette/nn/tflite_reader.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "marionette/io/input_error.hpp"
#include "marionette/nn/tflite_generated.h"

namespace marionette::nn {
namespace {

namespace fb = marionette::tflite;

// The operators' names where the message for an unsupported one needs them (TFLite's BuiltinOperator).
std::string operator_name(int code) {
  static constexpr std::pair<int, const char*> kNames[] = {
      {0, "ADD"},
      {1, "AVERAGE_POOL_2D"},
      {2, "CONCATENATION"},
      {3, "CONV_2D"},
      {4, "DEPTHWISE_CONV_2D"},
      {5, "DEPTH_TO_SPACE"},
      {6, "DEQUANTIZE"},
      {8, "FLOOR"},
      {9, "FULLY_CONNECTED"},
      {14, "LOGISTIC"},
      {17, "MAX_POOL_2D"},
      {18, "MUL"},
      {19, "RELU"},
      {20, "RELU_N1_TO_1"},
      {21, "RELU6"},
      {22, "RESHAPE"},
      {23, "RESIZE_BILINEAR"},
      {25, "SOFTMAX"},
      {28, "TANH"},
      {32, "CUSTOM"},
      {34, "PAD"},
      {39, "TRANSPOSE"},
      {40, "MEAN"},
      {41, "SUB"},
      {42, "DIV"},
      {43, "SQUEEZE"},
      {45, "STRIDED_SLICE"},
      {49, "SPLIT"},
      {54, "PRELU"},
      {55, "MAXIMUM"},
      {57, "MINIMUM"},
      {60, "PADV2"},
      {67, "TRANSPOSE_CONV"},
      {97, "RESIZE_NEAREST_NEIGHBOR"},
      {98, "LEAKY_RELU"},
      {114, "QUANTIZE"},
      {117, "HARD_SWISH"},
      {124, "DENSIFY"},
      {126, "BATCH_MATMUL"},
  };
  for (const auto& [value, name] : kNames)
    if (value == code) return fmt::format("{} ({})", name, code);
  return fmt::format("code {}", code);
}

Activation activation(fb::ActivationFunctionType a, const std::string& where) {
  switch (a) {
    case fb::ActivationFunctionType::NONE: return Activation::none;
    case fb::ActivationFunctionType::RELU: return Activation::relu;
    case fb::ActivationFunctionType::RELU_N1_TO_1: return Activation::relu_n1_to_1;
    case fb::ActivationFunctionType::RELU6: return Activation::relu6;
    default: break;
  }
  throw InputError(fmt::format("{}: fused activation {} is not supported", where, static_cast<int>(a)));
}

Padding padding(fb::Padding p, const std::string& where) {
  if (p == fb::Padding::SAME) return Padding::same;
  if (p == fb::Padding::VALID) return Padding::valid;
  throw InputError(fmt::format("{}: padding {} is neither SAME nor VALID", where, static_cast<int>(p)));
}

template <class T>
std::vector<int> ints(const flatbuffers::Vector<T>* v) {
  return v ? std::vector<int>(v->begin(), v->end()) : std::vector<int>{};
}

std::vector<int> index_vector(fb::SparseIndexVector type, const void* value, const std::string& where) {
  if (!value) type = fb::SparseIndexVector::NONE;  // a type without its table
  switch (type) {
    case fb::SparseIndexVector::Int32Vector: return ints(static_cast<const fb::Int32Vector*>(value)->values());
    case fb::SparseIndexVector::Uint16Vector: return ints(static_cast<const fb::Uint16Vector*>(value)->values());
    case fb::SparseIndexVector::Uint8Vector: return ints(static_cast<const fb::Uint8Vector*>(value)->values());
    default: break;
  }
  throw InputError(fmt::format("{}: a sparse dimension without its index array", where));
}

Sparsity read_sparsity(const fb::SparsityParameters& s, const std::string& where) {
  if (s.block_map() && s.block_map()->size() > 0)
    throw InputError(fmt::format("{}: block sparsity is not supported", where));
  Sparsity out;
  out.traversal_order = ints(s.traversal_order());
  if (s.dim_metadata())
    for (const fb::DimensionMetadata* d : *s.dim_metadata()) {
      SparseDimension dim;
      dim.dense = d->format() == fb::DimensionType::DENSE;
      if (!dim.dense && d->format() != fb::DimensionType::SPARSE_CSR)
        throw InputError(fmt::format("{}: unknown dimension format {}", where, static_cast<int>(d->format())));
      if (dim.dense) {
        dim.dense_size = d->dense_size();
      } else {
        dim.segments = index_vector(d->array_segments_type(), d->array_segments(), where);
        dim.indices = index_vector(d->array_indices_type(), d->array_indices(), where);
      }
      out.dimensions.push_back(std::move(dim));
    }
  return out;
}

// The buffer's bytes as `count` elements of the tensor's type (sizes checked by the caller).
template <class T>
std::vector<T> elements(const flatbuffers::Vector<std::uint8_t>& data) {
  std::vector<T> out(data.size() / sizeof(T));
  std::memcpy(out.data(), data.data(), out.size() * sizeof(T));  // TFLite buffers are little-endian, as we are
  return out;
}

Tensor read_tensor(const fb::Tensor& t, const fb::Model& model, std::size_t index, const std::string& name) {
  const std::string where = fmt::format("{}: tensor {}", name, index);
  Tensor out;
  out.name = t.name() ? t.name()->str() : std::string();
  out.shape = ints(t.shape());
  std::size_t element_size = 4;
  switch (t.type()) {
    case fb::TensorType::FLOAT32: out.type = DataType::float32; break;
    case fb::TensorType::FLOAT16: out.type = DataType::float16, element_size = 2; break;
    case fb::TensorType::INT32: out.type = DataType::int32; break;
    default:
      throw InputError(fmt::format("{} ({}): type {} is not supported (FLOAT32, FLOAT16, INT32 are)", where, out.name,
                                   fb::EnumNameTensorType(t.type())));
  }
  const std::size_t buffers = model.buffers() ? model.buffers()->size() : 0;
  if (t.buffer() >= buffers)
    throw InputError(fmt::format("{}: buffer {} outside the {} buffers", where, t.buffer(), buffers));
  const fb::Buffer* buffer = model.buffers()->Get(t.buffer());
  if (t.sparsity()) out.sparsity = read_sparsity(*t.sparsity(), where);
  const flatbuffers::Vector<std::uint8_t>* data = buffer ? buffer->data() : nullptr;
  if (!data || data->size() == 0) return out;  // an activation, or an empty constant refused by check_model
  if (!out.sparsity) {
    std::int64_t count = 1;
    for (int d : out.shape) {
      if (d < 1) throw InputError(fmt::format("{}: shape {} has a dimension below 1", where, format_shape(out.shape)));
      count *= d;
      if (count > (std::int64_t{1} << 32))
        throw InputError(fmt::format("{}: shape {} is too large", where, format_shape(out.shape)));
    }
    if (static_cast<std::int64_t>(data->size()) != count * static_cast<std::int64_t>(element_size))
      throw InputError(fmt::format("{}: buffer holds {} bytes, shape {} needs {}", where, data->size(),
                                   format_shape(out.shape), count * static_cast<std::int64_t>(element_size)));
  } else if (data->size() % element_size != 0) {
    throw InputError(fmt::format("{}: buffer of {} bytes is no whole number of elements", where, data->size()));
  }
  switch (out.type) {
    case DataType::float32: out.data = elements<float>(*data); break;
    case DataType::float16: out.data = elements<std::uint16_t>(*data); break;
    case DataType::int32: out.data = elements<std::int32_t>(*data); break;
  }
  return out;
}

Operation read_operation(const fb::Operator& o, const fb::Model& model, std::size_t index, const std::string& name) {
  const std::size_t codes = model.operator_codes() ? model.operator_codes()->size() : 0;
  if (o.opcode_index() >= codes)
    throw InputError(
        fmt::format("{}: operator {}: opcode {} outside the {} operator codes", name, index, o.opcode_index(), codes));
  const fb::OperatorCode& code = *model.operator_codes()->Get(o.opcode_index());
  // Files before schema 3a have only the byte-sized code; later ones keep it below 127 for old readers.
  const int builtin = std::max(static_cast<int>(code.builtin_code()), static_cast<int>(code.deprecated_builtin_code()));
  Operation op;
  op.inputs = ints(o.inputs());
  op.outputs = ints(o.outputs());
  const std::string where = fmt::format("{}: operator {} ({})", name, index, operator_name(builtin));
  // The options table, or a default one where the file leaves it out (flatc omits empty tables' defaults).
  const auto options = []<class T>(const T* table) {
    static const std::vector<std::uint8_t> empty = [] {
      flatbuffers::FlatBufferBuilder b;
      b.Finish(flatbuffers::Offset<flatbuffers::Table>(b.EndTable(b.StartTable())));
      return std::vector<std::uint8_t>(b.GetBufferPointer(), b.GetBufferPointer() + b.GetSize());
    }();
    return table ? table : flatbuffers::GetRoot<T>(empty.data());
  };
  switch (static_cast<fb::BuiltinOperator>(builtin)) {
    case fb::BuiltinOperator::ADD:
      op.type = OpType::add;
      op.activation = activation(options(o.builtin_options_as_AddOptions())->fused_activation_function(), where);
      break;
    case fb::BuiltinOperator::CONCATENATION: {
      const auto* c = options(o.builtin_options_as_ConcatenationOptions());
      op.type = OpType::concatenation;
      op.axis = c->axis();
      op.activation = activation(c->fused_activation_function(), where);
      break;
    }
    case fb::BuiltinOperator::CONV_2D: {
      const auto* c = options(o.builtin_options_as_Conv2DOptions());
      op.type = OpType::conv_2d;
      op.padding = padding(c->padding(), where);
      op.stride_w = c->stride_w(), op.stride_h = c->stride_h();
      op.dilation_w = c->dilation_w_factor(), op.dilation_h = c->dilation_h_factor();
      op.activation = activation(c->fused_activation_function(), where);
      break;
    }
    case fb::BuiltinOperator::DEPTHWISE_CONV_2D: {
      const auto* c = options(o.builtin_options_as_DepthwiseConv2DOptions());
      op.type = OpType::depthwise_conv_2d;
      op.padding = padding(c->padding(), where);
      op.stride_w = c->stride_w(), op.stride_h = c->stride_h();
      op.dilation_w = c->dilation_w_factor(), op.dilation_h = c->dilation_h_factor();
      op.activation = activation(c->fused_activation_function(), where);
      break;
    }
    case fb::BuiltinOperator::MAX_POOL_2D: {
      const auto* p = options(o.builtin_options_as_Pool2DOptions());
      op.type = OpType::max_pool_2d;
      op.padding = padding(p->padding(), where);
      op.stride_w = p->stride_w(), op.stride_h = p->stride_h();
      op.filter_w = p->filter_width(), op.filter_h = p->filter_height();
      op.activation = activation(p->fused_activation_function(), where);
      break;
    }
    case fb::BuiltinOperator::RESIZE_BILINEAR: {
      const auto* r = options(o.builtin_options_as_ResizeBilinearOptions());
      op.type = OpType::resize_bilinear;
      op.align_corners = r->align_corners(), op.half_pixel_centers = r->half_pixel_centers();
      break;
    }
    case fb::BuiltinOperator::DEPTH_TO_SPACE:
      op.type = OpType::depth_to_space;
      op.block_size = options(o.builtin_options_as_DepthToSpaceOptions())->block_size();
      break;
    case fb::BuiltinOperator::DENSIFY: op.type = OpType::densify; break;
    case fb::BuiltinOperator::DEQUANTIZE: op.type = OpType::dequantize; break;
    case fb::BuiltinOperator::LOGISTIC: op.type = OpType::logistic; break;
    case fb::BuiltinOperator::PAD: op.type = OpType::pad; break;
    case fb::BuiltinOperator::RESHAPE: op.type = OpType::reshape; break;
    default: {
      const std::string custom = code.custom_code() ? fmt::format(" \"{}\"", code.custom_code()->str()) : "";
      throw InputError(fmt::format("{}: operator {} uses operator {}{}, which is not supported", name, index,
                                   operator_name(builtin), custom));
    }
  }
  return op;
}

}  // namespace

Model read_tflite(std::span<const std::uint8_t> bytes, const std::string& name) {
  flatbuffers::Verifier verifier(bytes.data(), bytes.size());
  if (bytes.size() < 8 || !fb::ModelBufferHasIdentifier(bytes.data()))
    throw InputError(fmt::format("{}: expected a TensorFlow Lite model (identifier TFL3), found none", name));
  if (!fb::VerifyModelBuffer(verifier))
    throw InputError(fmt::format("{}: damaged TensorFlow Lite model (the FlatBuffers verifier refuses it)", name));
  const fb::Model& model = *fb::GetModel(bytes.data());
  if (!model.subgraphs() || model.subgraphs()->size() != 1)
    throw InputError(
        fmt::format("{}: expected one subgraph, found {}", name, model.subgraphs() ? model.subgraphs()->size() : 0));
  const fb::SubGraph& graph = *model.subgraphs()->Get(0);
  Model out;
  out.name = name;
  if (graph.tensors())
    for (std::size_t i = 0; i < graph.tensors()->size(); ++i)
      out.tensors.push_back(read_tensor(*graph.tensors()->Get(static_cast<flatbuffers::uoffset_t>(i)), model, i, name));
  if (graph.operators())
    for (std::size_t i = 0; i < graph.operators()->size(); ++i)
      out.operations.push_back(
          read_operation(*graph.operators()->Get(static_cast<flatbuffers::uoffset_t>(i)), model, i, name));
  out.inputs = ints(graph.inputs());
  out.outputs = ints(graph.outputs());
  check_model(out);
  return out;
}

Model load_tflite(const std::filesystem::path& path) {
  std::error_code error;
  if (std::filesystem::exists(path, error) && !std::filesystem::is_regular_file(path, error))
    throw InputError(fmt::format("{}: expected a file, found something else (a folder?)", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read: {}", path.string(), std::strerror(errno)));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size < 0) throw InputError(fmt::format("{}: cannot read: {}", path.string(), std::strerror(errno)));
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), size);
  if (!in) throw InputError(fmt::format("{}: cannot read: {}", path.string(), std::strerror(errno)));
  return read_tflite(bytes, path.string());
}

}  // namespace marionette::nn
