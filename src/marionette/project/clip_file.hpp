#pragma once
// Clips from another file onto a character by joint name: walk.fbx (animation only) onto arnaud.fbx,
// Geno_stance.bvh onto Geno.fbx.
#include <filesystem>

#include "marionette/character/character.hpp"

namespace marionette {

// Loads the file at `path` (anything open_document reads: a project gives its keys), puts each of its clips on
// `character`'s skeleton with retarget_clip_by_name and appends them to character.clips; the file's warnings, and one
// naming how many of the character's joints the file does not animate, go to character.warnings. Returns
// how many clips were appended. Throws InputError as open_document does, and "FILE: expected ..., found
// ..." when the file has no clips or no joint name in common with the character.
int load_clip_onto(Character& character, const std::filesystem::path& path);

}  // namespace marionette
