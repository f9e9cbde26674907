#include "marionette/io/match_script_file.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "marionette/io/file.hpp"
#include "marionette/io/json_input.hpp"

namespace marionette {
namespace {

using json = nlohmann::json;

// Every field of `object` is one of `names`.
void require_known_fields(const JsonReader& r, const json& object, const std::string& path,
                          std::initializer_list<std::string_view> names) {
  for (const auto& [name, value] : object.items()) {
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    const std::string where = path.empty() ? name : fmt::format("{}.{}", path, name);
    std::string quoted = json(name).dump(-1, ' ', false, json::error_handler_t::replace);
    if (quoted.size() > 40) quoted = quoted.substr(0, 36) + "...\"";
    r.fail(where, fmt::format("one of {}", fmt::join(names, ", ")), quoted);
  }
}

// A number in (0, max].
double positive_at_most(const JsonReader& r, const json& value, const std::string& path, double max) {
  const double v = r.number(value, path);
  if (!(v > 0 && v <= max)) r.fail(path, fmt::format("a number above 0 and at most {}", max), describe_json(value));
  return v;
}

MatchScriptKey read_key(const JsonReader& r, const json& entry, const std::string& path, double duration,
                        double previous_time) {
  if (!entry.is_object()) r.fail(path, "an object", describe_json(entry));
  require_known_fields(r, entry, path, {"t", "stick", "run", "dash", "strafe", "style"});
  MatchScriptKey key;
  const json& t = r.field(entry, path, "t");
  key.time = r.number(t, path + ".t");
  if (key.time < 0 || key.time > duration)
    r.fail(path + ".t", fmt::format("a time in [0, {}] (the duration)", duration), describe_json(t));
  if (key.time < previous_time)
    r.fail(path + ".t", fmt::format("a time at least the previous key's, {}", previous_time), describe_json(t));
  if (const auto stick = entry.find("stick"); stick != entry.end()) {
    key.stick = r.numbers<2>(*stick, path + ".stick");
    const double length = key.stick.norm();
    if (!(length <= 1 + kMatchStickTolerance))
      r.fail(path + ".stick", "a direction of length at most 1", fmt::format("one of length {}", length));
  }
  key.run = r.boolean(entry, path, "run", false);
  key.dash = r.boolean(entry, path, "dash", false);
  key.strafe = r.boolean(entry, path, "strafe", false);
  if (const auto style = entry.find("style"); style != entry.end()) {
    key.style = r.string(*style, path + ".style");
    if (key.style.empty() || key.style.size() > kMaxMatchStyleBytes)
      r.fail(path + ".style", fmt::format("a style name of 1 to {} bytes", kMaxMatchStyleBytes), describe_json(*style));
  }
  return key;
}

}  // namespace

const MatchScriptKey& key_at(const MatchScript& script, double time) {
  if (script.keys.empty()) throw std::invalid_argument("key_at: a script without keys");
  const auto after = std::upper_bound(script.keys.begin(), script.keys.end(), time,
                                      [](double t, const MatchScriptKey& key) { return t < key.time; });
  return after == script.keys.begin() ? script.keys.front() : *(after - 1);
}

MatchScript parse_match_script(std::string_view text, std::string_view file) {
  const JsonReader r{std::string(file)};
  const json root = parse_json_text(text, r.file());
  if (!root.is_object())
    r.fail("$", "an object {\"fps\": ..., \"duration\": ..., \"keys\": [...]}", describe_json(root));
  require_known_fields(r, root, "", {"fps", "duration", "keys"});
  MatchScript script;
  if (const auto fps = root.find("fps"); fps != root.end())
    script.fps = positive_at_most(r, *fps, "fps", kMaxMatchScriptFps);
  script.duration = positive_at_most(r, r.field(root, "$", "duration"), "duration", kMaxMatchScriptDuration);
  const json& keys = r.field(root, "$", "keys");
  if (!keys.is_array() || keys.empty() || keys.size() > kMaxMatchScriptKeys)
    r.fail("keys", fmt::format("an array of 1 to {} keys", kMaxMatchScriptKeys), describe_json(keys));
  script.keys.reserve(keys.size());
  double previous_time = 0;  // the first key: t >= 0 is all it needs
  for (std::size_t i = 0; i < keys.size(); ++i) {
    script.keys.push_back(read_key(r, keys[i], fmt::format("keys[{}]", i), script.duration, previous_time));
    previous_time = script.keys.back().time;
  }
  return script;
}

MatchScript read_match_script(const std::filesystem::path& path) {
  // 100 000 keys of every field fit in well under 64 MiB.
  return parse_match_script(read_file(path, std::size_t{64} << 20), path.string());
}

}  // namespace marionette
