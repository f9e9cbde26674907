#pragma once
// Humanoid maps (retarget/humanoid_map.hpp) as JSON, one preset per rig, editable by hand:
//   {"roles": {"hips": "Hips", "spine": ["Spine", "Spine1"], "neck": ["Neck"], "head": "Head",
//              "left_upper_arm": "LeftArm", ...}}
// Joints by name, so that the file survives edits that renumber joints; the chain roles (spine, neck) take an
// array from the hips (chest) outwards, or one name; a role that is absent or null is unmapped. Other
// top-level fields are skipped (info --humanoid --json adds the roles it left empty and its notes).
#include <filesystem>
#include <optional>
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
// Where the app keeps a character's preset: "walk.bvh" -> "walk.bvh.humanoid.json"; "builtin:" ->
// ~/.config/marionette/builtin.humanoid.json (or under $XDG_CONFIG_HOME).
std::filesystem::path humanoid_map_path(std::string_view character_source);

// A skeleton ready to retarget: its map and the reference pose the map holds on.
struct MappedHumanoid {
  HumanoidReference reference;
  HumanoidMap map;
};
// The map read from `map_file` where one is given, else the one found on the reference
// (find_humanoid_reference: `clip` at `time`, or the rest pose). Throws InputError as read_humanoid_map does,
// and "NAME: expected a humanoid skeleton, found no left_upper_leg, ...; NOTE..." when core roles stay empty
// (NAME: the map file, or `name`; the notes say why the detection left them empty).
MappedHumanoid map_humanoid(const Skeleton& skeleton, const Clip* clip, std::optional<double> time,
                            const std::filesystem::path& map_file, std::string_view name);

}  // namespace marionette
