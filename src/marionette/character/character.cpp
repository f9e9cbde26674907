#include "marionette/character/character.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "marionette/assimp/assimp_reader.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/course/course_reader.hpp"
#include "marionette/gltf/gltf_reader.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"

namespace marionette {
namespace {

// GltfFile or AssimpScene: a skeleton, meshes, keyframe clips and warnings.
template <class Imported>
Character from_imported(std::string_view spec, Imported imported) {
  Character c;
  c.source = std::string(spec);
  c.skeleton = std::move(imported.skeleton);
  c.meshes = std::move(imported.meshes);
  for (RawTrackClip& clip : imported.clips) c.clips.push_back({std::move(clip)});
  c.warnings = std::move(imported.warnings);
  if constexpr (requires { imported.unit_scale_factor; }) c.unit_scale_factor = imported.unit_scale_factor;
  return c;
}

bool is_gltf_extension(std::string_view ext) { return ext == ".gltf" || ext == ".glb"; }

}  // namespace

bool is_character_spec(std::string_view spec) {
  if (spec == kBuiltinSpec) return true;
  const std::string ext = lowercase_extension(spec);
  return ext == ".bvh" || is_gltf_extension(ext) || is_assimp_extension(ext);
}

Character load_character(std::string_view spec) {
  if (spec == kBuiltinSpec) return builtin_character();
  const std::filesystem::path path(spec);
  // A folder, a FIFO or a device is told as such, whatever its name ends in.
  refuse_non_regular_file(path);
  const std::string ext = lowercase_extension(path);
  if (ext == ".bvh") {
    BvhFile bvh = read_bvh(path);
    Character c;
    c.source = std::string(spec);
    c.skeleton = std::move(bvh.skeleton);
    c.channel_layout = bvh.motion.layout;
    bvh.motion.name = path.stem().string();
    c.clips.push_back({std::move(bvh.motion)});
    c.warnings = std::move(bvh.warnings);
    if (const std::optional<CourseFiles> course = find_course_files(path, c.warnings))
      c.meshes.push_back(read_course_mesh(c.skeleton, *course, c.warnings));
    return c;
  }
  if (is_gltf_extension(ext)) return from_imported(spec, read_gltf(path));
  if (is_assimp_extension(ext)) return from_imported(spec, read_assimp(path));
  throw InputError(
      fmt::format("{}: expected a file ending in .bvh, .gltf, .glb, .fbx or .dae, or \"builtin:\", "
                  "found \"{}\"",
                  spec, ext.empty() ? path.filename().string() : ext));
}

}  // namespace marionette
