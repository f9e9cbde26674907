#pragma once
// KHR_draco_mesh_compression: a primitive's triangles and some of its attributes compressed into one
// bufferView, decoded through the draco library (Debian's tinygltf is built without it).
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "marionette/gltf/gltf_accessor.hpp"

namespace draco {
class Mesh;
}

namespace marionette::gltf {

class DracoPrimitive {
 public:
  // Decodes the extension object of the primitive at `path` ("meshes[0].primitives[2]").
  DracoPrimitive(const Source& source, const tinygltf::Value& extension, const std::string& path);
  ~DracoPrimitive();
  DracoPrimitive(DracoPrimitive&&) noexcept;

  std::size_t vertex_count() const;
  // Three vertex indices per triangle.
  std::vector<std::uint32_t> triangle_indices() const;
  bool compresses(const std::string& attribute) const { return ids_.count(attribute) != 0; }
  // The attribute's values in the component type and count of `accessor` (which the primitive names for it),
  // tightly packed, for read_decoded_accessor.
  std::vector<std::uint8_t> attribute_bytes(const std::string& attribute, const tinygltf::Accessor& accessor) const;

 private:
  const Source* source_;
  std::string path_;
  std::unique_ptr<draco::Mesh> mesh_;
  std::map<std::string, int> ids_;  // attribute name -> draco unique id
};

}  // namespace marionette::gltf
