// parse_match_script on arbitrary bytes. InputError is the expected way to fail; anything else (a crash,
// another exception, a sanitizer report) is a bug. What parses must hold within the documented limits, and
// key_at must find the key that holds at any time.
#include <cmath>
#include <cstdint>
#include <string_view>

#include "marionette/io/input_error.hpp"
#include "marionette/io/match_script_file.hpp"

#include "fuzz_bug.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace marionette;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const MatchScript script = parse_match_script(text, "fuzz.json");
    if (!(script.fps > 0 && script.fps <= kMaxMatchScriptFps)) fuzz_bug("fps outside (0, 240]");
    if (!(script.duration > 0 && script.duration <= kMaxMatchScriptDuration)) fuzz_bug("duration outside (0, 3600]");
    if (script.fps * script.duration > kMaxMatchScriptFrames) fuzz_bug("too many frames");
    if (script.keys.empty() || script.keys.size() > kMaxMatchScriptKeys) fuzz_bug("a key count outside the limits");
    double previous = 0;
    for (const MatchScriptKey& key : script.keys) {
      if (!(key.time >= previous && key.time <= script.duration)) fuzz_bug("a key time out of order or range");
      if (!std::isfinite(key.stick.x()) || !std::isfinite(key.stick.y()) || key.stick.norm() > 1 + kMatchStickTolerance)
        fuzz_bug("a stick longer than 1");
      if (key.style.empty() || key.style.size() > kMaxMatchStyleBytes) fuzz_bug("a style name outside the limits");
      previous = key.time;
      if (key_at(script, key.time).time != key.time) fuzz_bug("key_at misses the key that starts at its time");
    }
    if (&key_at(script, -1.0) != &script.keys.front()) fuzz_bug("key_at before the first key is not the first");
    if (&key_at(script, script.duration) != &script.keys.back()) fuzz_bug("key_at at the end is not the last key");
  } catch (const InputError&) {
  }
  return 0;
}
