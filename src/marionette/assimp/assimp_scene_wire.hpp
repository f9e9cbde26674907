#pragma once
// An AssimpScene as bytes, for the child process that imports with assimp to hand its result back (see
// child_process.hpp): fixed-size little-endian numbers and length-prefixed arrays, in the order of the
// structs. The reading side trusts nothing: every count is checked against the bytes left before anything
// is allocated for it, and the result goes through the checks the importers use (Skeleton::add_joint,
// validate_skinned_mesh, validate_track_clip).
#include <string>
#include <string_view>

#include "marionette/assimp/assimp_reader.hpp"

namespace marionette {

std::string encode_assimp_scene(const AssimpScene& scene);
// Throws InputError "FILE: expected a scene from the assimp import, found bytes that are not one (...)".
AssimpScene decode_assimp_scene(std::string_view bytes, std::string_view file);

}  // namespace marionette
