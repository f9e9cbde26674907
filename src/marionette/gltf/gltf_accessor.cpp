#include "marionette/gltf/gltf_accessor.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "marionette/io/input_error.hpp"

namespace marionette::gltf {
namespace {

bool is_integer(int component_type) { return component_type != TINYGLTF_COMPONENT_TYPE_FLOAT; }

std::size_t component_size(int component_type) {
  return static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(component_type)));
}

int component_count(int type) { return tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(type)); }

// The end of `count` elements of `size` bytes, `stride` apart, from `offset`; saturates instead of wrapping.
std::uint64_t end_of(std::uint64_t offset, std::uint64_t count, std::uint64_t stride, std::uint64_t size) {
  std::uint64_t span = 0, end = 0;
  if (count == 0) return offset;
  if (__builtin_mul_overflow(count - 1, stride, &span) || __builtin_add_overflow(span, size, &span) ||
      __builtin_add_overflow(span, offset, &end))
    return std::numeric_limits<std::uint64_t>::max();
  return end;
}

template <class T>
double to_double(T v, bool normalized) {
  if constexpr (std::is_integral_v<T>) {
    if (!normalized) return static_cast<double>(v);
    // glTF 2.0, 3.11: signed values map to max(c / max, -1), unsigned to c / max.
    return std::max(static_cast<double>(v) / static_cast<double>(std::numeric_limits<T>::max()), -1.0);
  } else {
    return static_cast<double>(v);
  }
}

template <class T>
void decode_typed(const std::uint8_t* data, std::size_t count, std::size_t stride, int components, bool normalized,
                  double* out) {
  for (std::size_t e = 0; e < count; ++e) {
    const std::uint8_t* element = data + e * stride;
    for (int c = 0; c < components; ++c) {
      T v;
      std::memcpy(&v, element + static_cast<std::size_t>(c) * sizeof(T), sizeof(T));
      *out++ = to_double(v, normalized);
    }
  }
}

// Decodes `count` elements from `data` (already bounds-checked), `stride` bytes apart.
void decode(const std::uint8_t* data, std::size_t count, std::size_t stride, int component_type, int components,
            bool normalized, double* out) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return decode_typed<std::int8_t>(data, count, stride, components, normalized, out);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return decode_typed<std::uint8_t>(data, count, stride, components, normalized, out);
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return decode_typed<std::int16_t>(data, count, stride, components, normalized, out);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return decode_typed<std::uint16_t>(data, count, stride, components, normalized, out);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return decode_typed<std::uint32_t>(data, count, stride, components, normalized, out);
    default: return decode_typed<float>(data, count, stride, components, normalized, out);
  }
}

std::string where(const std::string& path, int accessor) { return fmt::format("{} (accessors[{}])", path, accessor); }

// Counts a read of `count` elements against the decoding limit.
void count_read(const Source& source, std::size_t count, int components, const std::string& at) {
  std::uint64_t bytes = 0;
  if (__builtin_mul_overflow(static_cast<std::uint64_t>(count), components * sizeof(double), &bytes))
    bytes = std::numeric_limits<std::uint64_t>::max();
  count_decoded(source, bytes, fmt::format("{} elements", count), at);
}

// The bytes of `count` elements of `element_size` bytes, `stride` apart, from `offset` in a view; fails when
// they run past it.
std::span<const std::uint8_t> element_bytes(const Source& source, std::span<const std::uint8_t> view, int view_index,
                                            std::uint64_t offset, std::size_t count, std::size_t stride,
                                            std::size_t element_size, const std::string& at) {
  const std::uint64_t end = end_of(offset, count, stride, element_size);
  if (end > view.size())
    source.fail(at,
                fmt::format("{} elements of {} bytes, {} apart, within bufferViews[{}] ({} bytes)", count, element_size,
                            stride, view_index, view.size()),
                fmt::format("bytes {} to {}", offset, end));
  return view.subspan(static_cast<std::size_t>(offset), static_cast<std::size_t>(end - offset));
}

void check_finite(const Source& source, const Elements& e, const std::string& at) {
  for (std::size_t i = 0; i < e.values.size(); ++i)
    if (!std::isfinite(e.values[i]))
      source.fail(at, "finite numbers", fmt::format("{} in element {}", e.values[i], i / e.components));
}

// Replaces the elements that accessor.sparse lists.
void apply_sparse(const Source& source, const tinygltf::Accessor& a, const std::string& at, Elements& out) {
  const auto& sparse = a.sparse;
  const std::string at_sparse = at + ".sparse";
  if (sparse.count < 1 || static_cast<std::size_t>(sparse.count) > a.count)
    source.fail(at_sparse + ".count", fmt::format("1 to {} (the accessor's count)", a.count),
                std::to_string(sparse.count));
  const auto n = static_cast<std::size_t>(sparse.count);
  const int index_type = sparse.indices.componentType;
  if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    source.fail(at_sparse + ".indices.componentType", "UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT",
                component_type_name(index_type));
  if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0)
    source.fail(at_sparse, "byteOffsets of at least 0", "a negative one");

  const std::size_t index_size = component_size(index_type);
  const std::span<const std::uint8_t> index_view =
      view_bytes(source, sparse.indices.bufferView, at_sparse + ".indices.bufferView");
  const auto index_data = element_bytes(source, index_view, sparse.indices.bufferView,
                                        static_cast<std::uint64_t>(sparse.indices.byteOffset), n, index_size,
                                        index_size, at_sparse + ".indices");
  std::vector<double> indices(n);
  decode(index_data.data(), n, index_size, index_type, 1, false, indices.data());

  const std::size_t element_size = out.components * component_size(a.componentType);
  const std::span<const std::uint8_t> value_view =
      view_bytes(source, sparse.values.bufferView, at_sparse + ".values.bufferView");
  const auto value_data =
      element_bytes(source, value_view, sparse.values.bufferView, static_cast<std::uint64_t>(sparse.values.byteOffset),
                    n, element_size, element_size, at_sparse + ".values");
  Elements values{out.components, std::vector<double>(n * out.components)};
  decode(value_data.data(), n, element_size, a.componentType, out.components, a.normalized, values.values.data());

  for (std::size_t k = 0; k < n; ++k) {
    if (indices[k] >= static_cast<double>(a.count))
      source.fail(at_sparse + ".indices", fmt::format("indices below the accessor's count {}", a.count),
                  fmt::format("{} at position {}", indices[k], k));
    std::copy_n(values[k].begin(), out.components,
                out.values.begin() + static_cast<std::ptrdiff_t>(indices[k]) * out.components);
  }
}

}  // namespace

void Source::fail(std::string_view path, std::string_view expected, std::string_view found) const {
  throw InputError(fmt::format("{}: {}: expected {}, found {}", file, path, expected, found));
}

void count_decoded(const Source& source, std::uint64_t bytes, std::string_view what, const std::string& path) {
  const std::uint64_t limit = source.file_bytes * kDecodedBytesPerFileByte + kDecodedBytesAllowance;
  if (bytes > limit - std::min(limit, source.decoded_bytes))
    source.fail(path,
                fmt::format("at most {} bytes of decoded data in all (the limit for {} bytes of file and buffers: {} "
                            "per byte, plus {} MiB)",
                            limit, source.file_bytes, kDecodedBytesPerFileByte, kDecodedBytesAllowance >> 20),
                fmt::format("{}, {} bytes more after {}", what, bytes, source.decoded_bytes));
  source.decoded_bytes += bytes;
}

std::string type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return fmt::format("type {}", type);
  }
}

std::string component_type_name(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
    default: return fmt::format("componentType {}", component_type);
  }
}

const tinygltf::Accessor& checked_accessor(const Source& source, int index, const AccessorRule& rule,
                                           const std::string& path) {
  const auto& accessors = source.model.accessors;
  if (index < 0 || static_cast<std::size_t>(index) >= accessors.size())
    source.fail(path, fmt::format("an accessor index below {}", accessors.size()), std::to_string(index));
  const tinygltf::Accessor& a = accessors[static_cast<std::size_t>(index)];
  const std::string at = where(path, index);
  if (std::find(rule.types.begin(), rule.types.end(), a.type) == rule.types.end()) {
    std::vector<std::string> names;
    for (int t : rule.types) names.push_back(type_name(t));
    source.fail(at, fmt::format("type {}", fmt::join(names, " or ")), type_name(a.type));
  }
  if (std::find(rule.component_types.begin(), rule.component_types.end(), a.componentType) ==
      rule.component_types.end()) {
    std::vector<std::string> names;
    for (int t : rule.component_types) names.push_back(component_type_name(t));
    source.fail(at, fmt::format("componentType {}", fmt::join(names, " or ")), component_type_name(a.componentType));
  }
  if (is_integer(a.componentType)) {
    if (rule.normalization == Normalization::Never && a.normalized)
      source.fail(at, "integers that are not normalized", "normalized: true");
    if (rule.normalization == Normalization::Required && !a.normalized)
      source.fail(at, fmt::format("normalized {} values", component_type_name(a.componentType)), "normalized: false");
  }
  if (a.count < 1) source.fail(at, "a count of at least 1", "0");
  return a;
}

std::span<const std::uint8_t> view_bytes(const Source& source, int index, const std::string& path) {
  const auto& views = source.model.bufferViews;
  if (index < 0 || static_cast<std::size_t>(index) >= views.size())
    source.fail(path, fmt::format("a bufferView index below {}", views.size()), std::to_string(index));
  const tinygltf::BufferView& view = views[static_cast<std::size_t>(index)];
  const auto& buffers = source.model.buffers;
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= buffers.size())
    source.fail(fmt::format("bufferViews[{}].buffer", index), fmt::format("a buffer index below {}", buffers.size()),
                std::to_string(view.buffer));
  const std::vector<unsigned char>& data = buffers[static_cast<std::size_t>(view.buffer)].data;
  const std::uint64_t end = end_of(view.byteOffset, 1, 0, view.byteLength);
  if (end > data.size())
    source.fail(fmt::format("bufferViews[{}]", index),
                fmt::format("a range within buffers[{}] ({} bytes)", view.buffer, data.size()),
                fmt::format("bytes {} to {}", view.byteOffset, end));
  return std::span<const std::uint8_t>(data.data() + view.byteOffset, view.byteLength);
}

const Elements& read_accessor(const Source& source, int index, const AccessorRule& rule, const std::string& path) {
  const tinygltf::Accessor& a = checked_accessor(source, index, rule, path);
  const std::string at = where(path, index);
  const int components = component_count(a.type);
  count_read(source, a.count, components, at);
  if (const auto it = source.decoded.find(index); it != source.decoded.end()) return it->second;
  const std::size_t element_size = static_cast<std::size_t>(components) * component_size(a.componentType);
  Elements out{components, {}};
  if (a.bufferView >= 0) {
    const std::span<const std::uint8_t> view = view_bytes(source, a.bufferView, at + ".bufferView");
    const std::size_t declared_stride = source.model.bufferViews[static_cast<std::size_t>(a.bufferView)].byteStride;
    if (declared_stride != 0 && declared_stride < element_size)
      source.fail(fmt::format("bufferViews[{}].byteStride", a.bufferView),
                  fmt::format("at least {} bytes, the size of an element of {}", element_size, at),
                  std::to_string(declared_stride));
    const std::size_t stride = declared_stride != 0 ? declared_stride : element_size;
    const auto bytes = element_bytes(source, view, a.bufferView, a.byteOffset, a.count, stride, element_size, at);
    out.values.resize(a.count * static_cast<std::size_t>(components));
    decode(bytes.data(), a.count, stride, a.componentType, components, a.normalized, out.values.data());
  } else {
    out.values.assign(a.count * static_cast<std::size_t>(components), 0.0);
  }
  if (a.sparse.isSparse) apply_sparse(source, a, at, out);
  check_finite(source, out, at);
  return source.decoded.emplace(index, std::move(out)).first->second;
}

Elements read_decoded_accessor(const Source& source, int index, const AccessorRule& rule, const std::string& path,
                               std::span<const std::uint8_t> bytes) {
  const tinygltf::Accessor& a = checked_accessor(source, index, rule, path);
  const int components = component_count(a.type);
  const std::size_t element_size = static_cast<std::size_t>(components) * component_size(a.componentType);
  if (bytes.size() % element_size != 0 || bytes.size() / element_size != a.count)
    source.fail(where(path, index), fmt::format("{} decoded elements of {} bytes", a.count, element_size),
                fmt::format("{} bytes", bytes.size()));
  count_read(source, a.count, components, where(path, index));
  Elements out{components, std::vector<double>(a.count * static_cast<std::size_t>(components))};
  decode(bytes.data(), a.count, element_size, a.componentType, components, a.normalized, out.values.data());
  check_finite(source, out, where(path, index));
  return out;
}

}  // namespace marionette::gltf
