#include "marionette/project/document.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "marionette/animation/bake.hpp"
#include "marionette/animation/limits.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/project/project.hpp"

namespace marionette {

bool is_project_spec(std::string_view spec) { return lowercase_extension(spec) == ".json"; }

Document open_document(std::string_view spec) {
  if (is_character_spec(spec)) return {load_character(spec), std::nullopt};
  const std::filesystem::path path(spec);
  // A folder, a FIFO or a device is told as such, whatever its name ends in.
  refuse_non_regular_file(path);
  if (!is_project_spec(spec)) {
    const std::string ext = lowercase_extension(path);
    throw InputError(
        fmt::format("{}: expected a file ending in .bvh, .gltf, .glb, .fbx, .dae or .json (an animation project), or "
                    "\"builtin:\", found \"{}\"",
                    spec, ext.empty() ? path.filename().string() : ext));
  }
  Project project = read_project(path);
  Document document{std::move(project.character),
                    ProjectKeys{resolve_character_spec(path, project.character_spec), std::move(project.clip)}};
  Character& c = document.character;
  c.source = std::string(spec);
  // At the project's frame rate, or coarser where a long clip or a large skeleton would make more samples
  // than the limits (kMaxLoadedProjectSamples, and kMaxBakedJointSamples in all).
  const RawPoseKeys& keys = document.project->clip;
  const double samples =
      std::max(1.0, std::min(kMaxLoadedProjectSamples,
                             std::floor(kMaxBakedJointSamples / std::max(c.skeleton.joint_count(), 1)) - 1));
  const double fps = std::min(keys.fps, samples / std::max(keys.duration(), 1.0));
  try {
    c.clips.insert(c.clips.begin(), Clip{keys_to_track_clip(c.skeleton, keys, fps, TrackInterpolation::CubicSpline)});
  } catch (const std::invalid_argument& e) {  // a skeleton of millions of joints
    throw InputError(fmt::format("{}: expected keys that can be sampled, found {}", spec, e.what()));
  }
  return document;
}

}  // namespace marionette
