#include "marionette/character/character.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "marionette/character/builtin.hpp"
#include "marionette/io/assimp_reader.hpp"
#include "marionette/io/bvh.hpp"
#include "marionette/io/course_reader.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/gltf_reader.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/project.hpp"

namespace marionette {
namespace {

// GltfFile or AssimpScene: a skeleton, meshes, keyframe clips and warnings.
template <class Imported>
Character from_imported(std::string_view spec, Imported imported) {
  Character c;
  c.source = std::string(spec);
  c.skeleton = std::move(imported.skeleton);
  c.meshes = std::move(imported.meshes);
  for (KeyframeClip& clip : imported.clips) c.clips.push_back({std::move(clip)});
  c.warnings = std::move(imported.warnings);
  if constexpr (requires { imported.unit_scale_factor; }) c.unit_scale_factor = imported.unit_scale_factor;
  return c;
}

}  // namespace

Character load_character(std::string_view spec) {
  if (spec == kBuiltinSpec) return builtin_character();
  const std::filesystem::path path(spec);
  // A folder, a FIFO or a device is told as such, whatever its name ends in.
  if (const std::string type = describe_non_regular_file(path); !type.empty())
    throw InputError(fmt::format("{}: expected a file, found {}", spec, type));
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
    if (const std::optional<CourseFiles> course = find_course_files(path, c.warnings))
      c.meshes.push_back(read_course_mesh(c.skeleton, *course, c.warnings));
    return c;
  }
  if (ext == ".gltf" || ext == ".glb") return from_imported(spec, read_gltf(path));
  if (is_assimp_extension(ext)) return from_imported(spec, read_assimp(path));
  if (ext == ".json") {
    // An animation project: its character with the keys, sampled as a cubic spline, as the first clip.
    Project project = read_project(path);
    Character c = std::move(project.character);
    c.source = std::string(spec);
    // At the project's frame rate, or at most 20 000 samples (and kMaxBakedJointSamples in all: a few hundred
    // MB) where a long clip or a large skeleton would make more.
    const double samples =
        std::max(1.0, std::min(2e4, std::floor(kMaxBakedJointSamples / std::max(c.skeleton.joint_count(), 1)) - 1));
    const double fps = std::min(project.clip.fps, samples / std::max(project.clip.duration(), 1.0));
    try {
      c.clips.insert(c.clips.begin(),
                     Clip{keys_to_keyframe_clip(c.skeleton, project.clip, fps, Interpolation::CubicSpline)});
    } catch (const std::invalid_argument& e) {  // a skeleton of millions of joints
      throw InputError(fmt::format("{}: expected keys that can be sampled, found {}", spec, e.what()));
    }
    return c;
  }
  throw InputError(fmt::format(
      "{}: expected a file ending in .bvh, .gltf, .glb, .fbx, .dae or .json (an animation project), or \"builtin:\", "
      "found \"{}\"", spec,
      ext.empty() ? path.filename().string() : ext));
}

}  // namespace marionette
