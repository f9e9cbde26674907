#include "marionette/project/document.hpp"

#include <algorithm>
#include <filesystem>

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
  if (!is_project_spec(spec)) {
    const std::string ext = lowercase_extension(path);
    throw InputError(fmt::format(
        "{}: expected a file ending in .bvh, .gltf, .glb, .fbx, .dae or .json (an animation project), or "
        "\"builtin:\", found \"{}\"",
        spec, ext.empty() ? path.filename().string() : ext));
  }
  Project project = read_project(path);
  Document document{std::move(project.character),
                    ProjectKeys{resolve_character_spec(path, project.character_spec), std::move(project.clip)}};
  Character& c = document.character;
  c.source = std::string(spec);
  // At the project's frame rate, or coarser where a long clip would make more samples than the limit.
  const RawPoseKeys& keys = document.project->clip;
  const double fps = std::min(keys.fps, kMaxLoadedProjectSamples / std::max(keys.duration(), 1.0));
  c.clips.insert(c.clips.begin(), Clip{keys_to_keyframe_clip(c.skeleton, keys, fps, Interpolation::CubicSpline)});
  return document;
}

}  // namespace marionette
