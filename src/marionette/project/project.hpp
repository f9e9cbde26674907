#pragma once
// Animation projects: keys laid on a character, saved as JSON.
//
//   {"format": "marionette-keys", "version": 1,
//    "character": "builtin:" or a path relative to the project's folder,
//    "name": "wave", "length": 6.0, "fps": 30, "loop": true,
//    "keys": [{"time": 0.5, "interpolation": "spline", "ease_in": false, "ease_out": false,
//              "joints": {"Hips": {"rotation": [x, y, z, w], "translation": [x, y, z]}, ...}}, ...]}
//
// A key's joints hold each joint's local rotation (a quaternion as glTF writes it, x y z w) and translation
// (the file's units), by joint name. Names may hold any bytes (BVH files are not always UTF-8): they are
// written through escape_bytes (io/json_input.hpp), so the JSON text holds a stray byte as \\xNN and a
// backslash as \\\\, and read back exactly; UTF-8 names without a backslash are written as they are. Files
// written before that hold U+FFFD for stray bytes: such a name finds the one joint it can mean.
//
// Written files list every joint; hand-written ones may leave joints out (they take the rest pose), leave out
// "translation" (the rest translation) and give "euler" instead of "rotation": degrees
// in the joint's editing_order (its own channel order for BVH, else X Y Z). "name", "fps" (30), "loop" (false),
// "interpolation"
// ("spline") and the eases (false) are optional; keys are sorted by time when read.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "marionette/animation/keys.hpp"
#include "marionette/character/character.hpp"

namespace marionette {

inline constexpr int kProjectVersion = 1;
inline constexpr std::string_view kProjectFormat = "marionette-keys";
// What a project may hold, so that a small file cannot ask for gigabytes: keys, and keys times the
// character's joints. Each key holds a pose of every joint, and each joint pose takes about 330 bytes once
// read and built for playing (56 as a key, 272 as its curve to the next key): some 660 MB at the limit,
// which is 90 000 keys of a 22-joint character.
inline constexpr std::size_t kMaxProjectKeys = 200'000;
inline constexpr std::size_t kMaxProjectJointPoses = 2'000'000;
// The largest translation component a key may give, in the file's units.
inline constexpr double kMaxProjectTranslation = 1e9;

struct Project {
  std::string character_spec;  // as the file gives it: "builtin:" or relative to the project's folder
  Character character;         // loaded from it
  RawPoseKeys clip;
};

// Reads a project and its character. Throws InputError: "FILE:LINE:COL: expected X, found Y" for broken JSON
// (and numbers past the range of a double), "FILE: JSON.PATH: expected X, found Y" for a missing or mistyped
// field, an unknown joint, a character that is a project (this one by any name, or another), a translation
// past kMaxProjectTranslation and more keys than the limits above, and "FILE: made by a newer Marionette
// (version N), this one reads version 1".
Project read_project(const std::filesystem::path& path);
// The same from text; `path` names it in messages and anchors a relative character path.
Project parse_project(std::string_view text, const std::filesystem::path& path);

// The JSON text. `character_spec` is "builtin:" or a path, relative to the working folder or absolute; it is
// written relative to the project's folder.
std::string format_project(const std::filesystem::path& path, std::string_view character_spec, const Skeleton& skeleton,
                           const RawPoseKeys& clip);
// Writes format_project atomically (a temporary file beside `path`, then a rename).
void write_project(const std::filesystem::path& path, std::string_view character_spec, const Skeleton& skeleton,
                   const RawPoseKeys& clip);

// The character spec a project's character path resolves to from the working folder.
std::string resolve_character_spec(const std::filesystem::path& project_path, std::string_view spec);

}  // namespace marionette
