#pragma once
// A character: a skeleton, its skinned meshes and its clips, from a file or built in.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "marionette/animation/clip.hpp"
#include "marionette/skeleton/channel_layout.hpp"
#include "marionette/skeleton/skeleton.hpp"
#include "marionette/skinning/skinned_mesh.hpp"

namespace marionette {

struct Character {
  std::string source;  // the path it came from, or "builtin:"
  Skeleton skeleton;
  // BVH (and the built-in character): how the file lays out its joints' channels, which also gives each joint's
  // editing_order. None for glTF, FBX and COLLADA.
  std::optional<ChannelLayout> channel_layout;
  std::vector<SkinnedMesh> meshes;  // bound to `skeleton` (inverse_bind has one matrix per joint)
  std::vector<Clip> clips;
  std::vector<std::string> warnings;
  // FBX: the file's unit in centimetres (GlobalSettings UnitScaleFactor), where it says; positions stay in
  // file units.
  std::optional<double> unit_scale_factor;

  const ChannelLayout* layout() const { return channel_layout ? &*channel_layout : nullptr; }
};

// "builtin:" or a path (.bvh, .gltf, .glb, .fbx, .dae; a .bvh with NAME.bvhobj, NAME.names and NAME.weights
// beside it is a course-format skinned character). Throws InputError for an unreadable or malformed file or an
// unknown kind. Animation projects, which name a character, are opened a layer above (project/document.hpp).
Character load_character(std::string_view spec);
// Whether load_character reads `spec` by its kind: "builtin:" or one of those extensions, in any case.
bool is_character_spec(std::string_view spec);

}  // namespace marionette
