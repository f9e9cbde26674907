#pragma once
// A character: a skeleton, its skinned meshes and its clips, from a file or built in.
#include <string>
#include <string_view>
#include <vector>

#include "marionette/animation/clip.hpp"
#include "marionette/skeleton/skeleton.hpp"
#include "marionette/skinning/skinned_mesh.hpp"

namespace marionette {

struct Character {
  std::string source;  // the path it came from, or "builtin:"
  Skeleton skeleton;
  std::vector<SkinnedMesh> meshes;  // bound to `skeleton` (inverse_bind has one matrix per joint)
  std::vector<Clip> clips;
  std::vector<std::string> warnings;
};

// "builtin:" or a path (.bvh, .gltf, .glb, .fbx, .dae; a .bvh with NAME.bvhobj, NAME.names and NAME.weights
// beside it is a course-format skinned character). Throws InputError for an unreadable or malformed file or an
// unknown kind.
Character load_character(std::string_view spec);

}  // namespace marionette
