#pragma once
// The built-in default, written in code: a 22-joint humanoid in centimetres (1.75 m, y up, facing +z,
// T-pose at rest) with a looping in-place walk of two 1.1 s strides at 30 fps, and a smooth closed skin of
// about 34 000 triangles with 4 influences per vertex (builtin_skin.hpp).
#include "marionette/character/character.hpp"

namespace marionette {

inline constexpr std::string_view kBuiltinSpec = "builtin:";

Character builtin_character();

}  // namespace marionette
