#include "marionette/gltf/gltf_draco.hpp"

#include <array>
#include <cstring>

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>
#include <fmt/format.h>

namespace marionette::gltf {
namespace {

int component_count(int type) { return tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(type)); }

// Every vertex's value of `attribute` converted to T, `components` per vertex.
template <class T>
std::vector<std::uint8_t> convert(const Source& source, const draco::Mesh& mesh, const draco::PointAttribute& attribute,
                                  int components, const std::string& at) {
  const std::size_t element_size = static_cast<std::size_t>(components) * sizeof(T);
  std::vector<std::uint8_t> bytes(mesh.num_points() * element_size);
  std::array<T, 16> value{};  // the most components a glTF type has
  for (draco::PointIndex p(0); p < mesh.num_points(); ++p) {
    const draco::AttributeValueIndex index = attribute.mapped_index(p);
    if (index.value() >= attribute.size())
      source.fail(at, fmt::format("value indices below {}", attribute.size()),
                  fmt::format("{} at vertex {}", index.value(), p.value()));
    if (!attribute.ConvertValue<T>(index, static_cast<std::int8_t>(components), value.data()))
      source.fail(at, "values that fit the accessor's componentType",
                  fmt::format("one that does not at vertex {}", p.value()));
    std::memcpy(bytes.data() + p.value() * element_size, value.data(), element_size);
  }
  return bytes;
}

}  // namespace

DracoPrimitive::DracoPrimitive(const Source& source, const tinygltf::Value& extension, const std::string& path)
    : source_(&source), path_(path + ".extensions.KHR_draco_mesh_compression") {
  if (!extension.IsObject()) source.fail(path_, "an object", "another JSON value");
  const tinygltf::Value& view = extension.Get("bufferView");
  if (!view.IsInt()) source.fail(path_ + ".bufferView", "a bufferView index", "none");
  const tinygltf::Value& attributes = extension.Get("attributes");
  if (!attributes.IsObject()) source.fail(path_ + ".attributes", "an object of draco attribute ids", "none");
  for (const std::string& name : attributes.Keys()) {
    const tinygltf::Value& id = attributes.Get(name);
    if (!id.IsInt() || id.GetNumberAsInt() < 0)
      source.fail(path_ + ".attributes." + name, "a draco attribute id", "another JSON value");
    ids_[name] = id.GetNumberAsInt();
  }

  const std::span<const std::uint8_t> bytes = view_bytes(source, view.GetNumberAsInt(), path_ + ".bufferView");
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok())
    source.fail(path_, "draco mesh data", fmt::format("data draco rejects: {}", decoded.status().error_msg_string()));
  mesh_ = std::move(decoded).value();
}

DracoPrimitive::~DracoPrimitive() = default;
DracoPrimitive::DracoPrimitive(DracoPrimitive&&) noexcept = default;

std::size_t DracoPrimitive::vertex_count() const { return mesh_->num_points(); }

std::vector<std::uint32_t> DracoPrimitive::triangle_indices() const {
  std::vector<std::uint32_t> indices;
  indices.reserve(static_cast<std::size_t>(mesh_->num_faces()) * 3);
  for (draco::FaceIndex f(0); f < mesh_->num_faces(); ++f)
    for (const draco::PointIndex& p : mesh_->face(f)) indices.push_back(p.value());
  return indices;
}

std::vector<std::uint8_t> DracoPrimitive::attribute_bytes(const std::string& name,
                                                          const tinygltf::Accessor& accessor) const {
  const std::string at = path_ + ".attributes." + name;
  const draco::PointAttribute* attribute = mesh_->GetAttributeByUniqueId(static_cast<std::uint32_t>(ids_.at(name)));
  if (attribute == nullptr)
    source_->fail(at, "the id of an attribute in the draco data", std::to_string(ids_.at(name)));
  const int components = component_count(accessor.type);
  if (attribute->num_components() != components)
    source_->fail(at, fmt::format("{} components, as its accessor declares", components),
                  std::to_string(attribute->num_components()));
  if (accessor.count != mesh_->num_points())
    source_->fail(at, fmt::format("{} vertices, its accessor's count", accessor.count),
                  fmt::format("{} in the draco data", mesh_->num_points()));
  switch (accessor.componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return convert<std::int8_t>(*source_, *mesh_, *attribute, components, at);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return convert<std::uint8_t>(*source_, *mesh_, *attribute, components, at);
    case TINYGLTF_COMPONENT_TYPE_SHORT: return convert<std::int16_t>(*source_, *mesh_, *attribute, components, at);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return convert<std::uint16_t>(*source_, *mesh_, *attribute, components, at);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return convert<std::uint32_t>(*source_, *mesh_, *attribute, components, at);
    default: return convert<float>(*source_, *mesh_, *attribute, components, at);
  }
}

}  // namespace marionette::gltf
