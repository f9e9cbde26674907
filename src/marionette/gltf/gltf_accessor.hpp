#pragma once
// Reading glTF accessors without trusting them: every index, offset, stride and count is checked against the
// bytes really there before anything is read, and every value must be finite. glTF's binary data has no lines,
// so messages name the JSON path of the reference: "FILE: PATH: expected X, found Y".
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "marionette/gltf/gltf_tinygltf.hpp"

namespace marionette::gltf {

// An accessor's elements as doubles, `components` per element.
struct Elements {
  int components = 1;
  std::vector<double> values;

  std::size_t count() const { return values.size() / static_cast<std::size_t>(components); }
  std::span<const double> operator[](std::size_t e) const {
    return std::span(values).subspan(e * static_cast<std::size_t>(components), static_cast<std::size_t>(components));
  }
};

// Bytes of decoded data (8 per accessor component) that all reads of a file may hand out together: 16 per byte
// of the file and its buffers, plus 64 MiB for accessors without a bufferView, which no bytes back. Every read
// counts, so an accessor that 8 primitives or 20 channels share counts 8 or 20 times, as the copies they make
// do; a 3 KB file cannot ask for gigabytes.
inline constexpr std::uint64_t kDecodedBytesPerFileByte = 16;
inline constexpr std::uint64_t kDecodedBytesAllowance = std::uint64_t{64} << 20;

// The parsed file and its name for messages.
struct Source {
  const tinygltf::Model& model;
  std::string file;
  std::uint64_t file_bytes = 0;  // of the file and its buffers, for the decoding limit

  // Reading accessors does not change the source: each is decoded once, and the bytes all reads handed out
  // are counted against the limit.
  mutable std::map<int, Elements> decoded = {};
  mutable std::uint64_t decoded_bytes = 0;

  // Throws InputError("FILE: PATH: expected X, found Y").
  [[noreturn]] void fail(std::string_view path, std::string_view expected, std::string_view found) const;
};

// How a use of an accessor reads integer components (glTF 2.0, section 3.11 and KHR_mesh_quantization).
enum class Normalization { Never, Required, Either };

// What a use of an accessor allows. Integer components are read as integers, or mapped to [0, 1] ([-1, 1]
// when signed) where the accessor is normalized.
struct AccessorRule {
  std::vector<int> types;            // TINYGLTF_TYPE_*
  std::vector<int> component_types;  // TINYGLTF_COMPONENT_TYPE_*
  Normalization normalization = Normalization::Never;
};

// Counts `bytes` of decoded data that a read hands out (`what` says what they hold, for the message) against
// the decoding limit; fails at `path`, naming the limit, where they would pass it. For data that grows with
// what the file lists, not with its bytes (inverse bind matrices per mesh, tracks per animation and joint).
void count_decoded(const Source& source, std::uint64_t bytes, std::string_view what, const std::string& path);

// accessors[index], after checking that it exists and suits `rule`. `path` is the JSON path of the reference,
// e.g. "skins[0].inverseBindMatrices".
const tinygltf::Accessor& checked_accessor(const Source& source, int index, const AccessorRule& rule,
                                           const std::string& path);

// Checks accessors[index] and its data, then reads it with its sparse substitutions applied (once; later reads
// return the same elements). Fails where the read would pass the decoding limit, before allocating.
const Elements& read_accessor(const Source& source, int index, const AccessorRule& rule, const std::string& path);

// The same accessor's elements from bytes decoded elsewhere (KHR_draco_mesh_compression): exactly its count of
// elements in its component type, tightly packed. Counts against the decoding limit like read_accessor.
Elements read_decoded_accessor(const Source& source, int index, const AccessorRule& rule, const std::string& path,
                               std::span<const std::uint8_t> bytes);

// The bytes of bufferViews[index] after checking that they lie within their buffer; `path` refers to the view.
std::span<const std::uint8_t> view_bytes(const Source& source, int index, const std::string& path);

// "SCALAR", "VEC3", ... and "FLOAT", "UNSIGNED_SHORT", ... for messages.
std::string type_name(int type);
std::string component_type_name(int component_type);

}  // namespace marionette::gltf
