#pragma once
// glTF 2.0 import: .gltf (buffers in external files or data: URIs) and .glb, KHR_draco_mesh_compression and
// KHR_mesh_quantization included.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "marionette/animation/raw_track_clip.hpp"
#include "marionette/skeleton/skeleton.hpp"
#include "marionette/skinning/skinned_mesh.hpp"

namespace marionette {

struct GltfFile {
  // The nodes of the default scene, and the trees holding the joints of the skins its meshes use, parents
  // first, each at its rest transform (TRS, or its matrix decomposed). A node that only holds a skinned mesh
  // (no children, no skin lists it) is left out: glTF ignores its transform.
  Skeleton skeleton;
  // One per TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN primitive of each mesh node, in node index order, then
  // primitive order. A mesh without a skin is bound rigidly to its node.
  std::vector<SkinnedMesh> meshes;
  std::vector<RawTrackClip> clips;    // one per animation; morph-target weights are left out
  std::vector<std::string> warnings;  // "FILE: warning: PATH: ..."
};

// Reads glTF from memory: JSON text or GLB bytes, whatever `file` is called, which names it in messages;
// external buffers resolve against `base_dir`. Throws InputError ("FILE: PATH: expected X, found Y", PATH a
// JSON path such as meshes[2].primitives[0].attributes.JOINTS_0) for anything malformed: bad JSON, an index
// or accessor out of range, data past the end of a buffer, a non-finite number, a node matrix with shear.
GltfFile parse_gltf(std::string_view bytes, std::string_view file, const std::filesystem::path& base_dir);
GltfFile read_gltf(const std::filesystem::path& path);

}  // namespace marionette
