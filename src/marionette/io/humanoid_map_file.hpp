#pragma once
// Humanoid maps (retarget/humanoid_map.hpp) as JSON, one preset per rig, editable by hand:
//   {"roles": {"hips": "Hips", "spine": ["Spine", "Spine1"], "neck": ["Neck"], "head": "Head",
//              "left_upper_arm": "LeftArm", ...}}
// Joints by name, so that the file survives edits that renumber joints; the chain roles (spine, neck) take an
// array from the hips (chest) outwards, or one name; a role that is absent or null is unmapped. Other
// top-level fields are skipped (info --humanoid --json adds the roles it left empty and its notes).
#include <filesystem>
#include <string>
#include <string_view>

#include "marionette/retarget/humanoid_map.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

std::string format_humanoid_map(const Skeleton& skeleton, const HumanoidMap& map);
// Throws InputError "FILE:LINE:COL: expected X, found Y" at the token that is wrong: malformed JSON, an
// unknown or repeated role, a name that is no joint of `skeleton`, a joint in two roles, a value that is not
// a name (or, for the chain roles, an array of names).
HumanoidMap parse_humanoid_map(const Skeleton& skeleton, std::string_view text, std::string_view file);
HumanoidMap read_humanoid_map(const Skeleton& skeleton, const std::filesystem::path& path);
// Atomic: a temporary file beside `path`, then a rename.
void write_humanoid_map(const std::filesystem::path& path, const Skeleton& skeleton, const HumanoidMap& map);

}  // namespace marionette
