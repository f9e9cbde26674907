#include "marionette/character/character.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <fmt/format.h>

#include "marionette/character/builtin.hpp"
#include "marionette/io/bvh.hpp"
#include "marionette/io/input_error.hpp"

namespace marionette {

Character load_character(std::string_view spec) {
  if (spec == kBuiltinSpec) return builtin_character();
  const std::filesystem::path path(spec);
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".bvh") {
    BvhFile bvh = read_bvh(path);
    Character c;
    c.source = std::string(spec);
    c.skeleton = std::move(bvh.skeleton);
    bvh.motion.name = path.stem().string();
    c.clips.push_back({std::move(bvh.motion)});
    c.warnings = std::move(bvh.warnings);
    return c;
  }
  throw InputError(fmt::format("{}: expected a file ending in .bvh (or \"builtin:\"), found \"{}\"", spec,
                               ext.empty() ? path.filename().string() : ext));
}

}  // namespace marionette
