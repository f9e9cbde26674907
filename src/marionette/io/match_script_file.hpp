#pragma once
// The input of a headless motion-matching run (`marionette match run DB.mmdb --input INPUT.json`): the
// player's stick and buttons over time, as JSON:
//   {"fps": 60, "duration": 11,
//    "keys": [{"t": 0, "stick": [0, 1]}, {"t": 3, "stick": [1, 0]}, {"t": 6, "stick": [1, 0], "run": true},
//             {"t": 9, "stick": [0, 0]}]}
// `stick` is the desired direction in the world's ground plane (x, z; +Y is up), its length in [0, 1] the
// fraction of the gait's speed. Each key holds from its `t` until the next key's. `run`, `dash` and `strafe`
// default to false and `style` to "normal" in every key: a key never inherits from the one before, so each
// reads on its own. `fps` defaults to 60; `duration` and `keys` are required. Unknown fields are errors, so
// that a misspelt button is not silently ignored.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace marionette {

// What a script may ask for: a frame rate above 0 up to this, a duration above 0 up to this (seconds), ...
inline constexpr double kMaxMatchScriptFps = 240.0;
inline constexpr double kMaxMatchScriptDuration = 3600.0;
// ... so at most this many frames, which the two bounds above already keep it under.
inline constexpr double kMaxMatchScriptFrames = 1'000'000.0;
static_assert(kMaxMatchScriptFps * kMaxMatchScriptDuration <= kMaxMatchScriptFrames);
// 1 to this many keys, each style name 1 to this many bytes.
inline constexpr std::size_t kMaxMatchScriptKeys = 100'000;
inline constexpr std::size_t kMaxMatchStyleBytes = 64;
// A stick may be this much longer than 1 (rounding in a written unit vector); longer is an error.
inline constexpr double kMatchStickTolerance = 1e-9;

struct MatchScriptKey {
  double time = 0;
  Eigen::Vector2d stick = Eigen::Vector2d::Zero();  // world x, z
  bool run = false, dash = false, strafe = false;
  std::string style = "normal";
};

struct MatchScript {
  double fps = 60.0;
  double duration = 0.0;
  std::vector<MatchScriptKey> keys;  // times non-decreasing, each in [0, duration]
};

// The key in force at `time`: the last with t <= time, or the first key before it. Throws
// std::invalid_argument for a script without keys (every parsed script has one).
const MatchScriptKey& key_at(const MatchScript& script, double time);

// Throws InputError: "FILE:LINE:COL: expected JSON, found X (reason)" for text that does not parse, and
// "FILE: PATH: expected X, found Y" for a field outside the limits above (PATH such as keys[2].stick).
MatchScript parse_match_script(std::string_view text, std::string_view file);
MatchScript read_match_script(const std::filesystem::path& path);

}  // namespace marionette
