#pragma once
// Clips from another file onto a character: by joint name where both are one rig (walk.fbx, animation only,
// onto arnaud.fbx; Geno_stance.bvh onto Geno.fbx), through their humanoid maps where the skeletons differ (a
// Bandai walk onto the built-in character).
#include <filesystem>

#include "marionette/character/character.hpp"

namespace marionette {

// Loads the file at `path` (anything open_document reads: a project gives its keys), puts each of its clips on
// `character`'s skeleton and appends them to character.clips. Where every joint of the smaller skeleton has a
// namesake in the other, by retarget_clip_by_name; otherwise through both skeletons' humanoid maps
// (retarget_clip, sampled at the clip's frame rate or 30 fps, feet planted), and by name again where a map
// misses core roles but some names match. The file's warnings, and a note saying which way and how many of
// the character's joints have a namesake, go to character.warnings. `character`'s own clips, if any, give its
// reference pose (see find_humanoid_reference). Returns how many clips were appended. Throws InputError as
// open_document does, "FILE: expected a file with clips, found none", and, when no name is in common and a
// skeleton is no humanoid, "NAME: expected a humanoid skeleton, found no left_upper_leg, ...".
int load_clip_onto(Character& character, const std::filesystem::path& path);

}  // namespace marionette
