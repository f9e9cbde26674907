#pragma once
// What the CLI and the app open: a character file, "builtin:", or an animation project (keys on a character).
#include <optional>
#include <string>
#include <string_view>

#include "marionette/animation/keys.hpp"
#include "marionette/character/character.hpp"

namespace marionette {

// A project's keys, as the timeline edits and saves them again.
struct ProjectKeys {
  std::string character_spec;  // the project's character, resolved from the working folder
  KeyedClip clip;
};

struct Document {
  // A project's character has the keys, sampled as a cubic spline, as its first clip.
  Character character;
  std::optional<ProjectKeys> project;  // when the document is a project
};

// Whether `spec` names an animation project (.json, in any case).
bool is_project_spec(std::string_view spec);
// load_character for a character file, read_project (then its character, once) for a project. Throws
// InputError as they do, and "SPEC: expected a file ending in ..., found ..." for an unknown kind.
Document open_document(std::string_view spec);

}  // namespace marionette
