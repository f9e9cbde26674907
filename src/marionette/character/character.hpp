#pragma once
// A character: a skeleton and its clips, from a file or built in. Later: skinned meshes.
#include <string>
#include <string_view>
#include <vector>

#include "marionette/animation/clip.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

struct Character {
  std::string source;  // the path it came from, or "builtin:"
  Skeleton skeleton;
  std::vector<Clip> clips;
  std::vector<std::string> warnings;
};

// "builtin:" or a path (.bvh). Throws InputError for an unreadable or malformed file or an unknown kind.
Character load_character(std::string_view spec);

}  // namespace marionette
