// `marionette bake PROJECT.json [--fps N] --out CLIP.bvh|CLIP.glb`: keys sampled into a file other tools play.
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/animation/limits.hpp"
#include "marionette/project/project.hpp"

namespace marionette::cli {
namespace {

struct BakeOptions {
  std::string project;
  std::string out;
  std::optional<double> fps;
  std::string interpolation = "cubicspline";
};

void run_bake(const BakeOptions& o) {
  const std::filesystem::path out(o.out);
  require_extension("--out", o.out, {".bvh", ".glb"});
  if (o.fps && !(std::isfinite(*o.fps) && *o.fps > 0.0 && *o.fps <= kMaxFps))
    throw UsageError(fmt::format("bake: expected --fps in (0, {}], found {}", kMaxFps, *o.fps));
  const Project project = read_project(o.project);
  for (const std::string& w : project.character.warnings) fmt::print(stderr, "{}\n", w);
  const Character& character = project.character;
  const double fps = o.fps.value_or(project.clip.fps);
  if (project.clip.duration() * fps >= kMaxBakedSamples)
    throw UsageError(fmt::format("bake: {} s at {} fps is more than {} samples; give a lower --fps",
                                 project.clip.duration(), fps, kMaxBakedSamples));
  const int joints = std::max(character.skeleton.joint_count(), 1);
  if ((project.clip.duration() * fps + 2.0) * joints > kMaxBakedJointSamples)
    throw UsageError(fmt::format("bake: {} s at {} fps of {} joints is more than {} joint samples; give a lower --fps",
                                 project.clip.duration(), fps, joints, kMaxBakedJointSamples));
  nlohmann::ordered_json summary;
  summary["out"] = o.out;
  summary["keys"] = project.clip.keys.size();
  summary["duration"] = project.clip.duration();
  summary["fps"] = fps;
  const bool bvh = out.extension() == ".bvh";
  const TrackInterpolation interpolation =
      o.interpolation == "linear" ? TrackInterpolation::Linear : TrackInterpolation::CubicSpline;
  summary["frames"] = write_motion_file(out, character, project.clip, fps, interpolation);
  if (!bvh) summary["interpolation"] = o.interpolation;
  print_json(summary);
}

}  // namespace

void add_bake_command(CLI::App& app) {
  auto o = std::make_shared<BakeOptions>();
  auto* cmd = app.add_subcommand("bake", "Sample an animation project's keys into a BVH or glTF clip");
  cmd->add_option("PROJECT", o->project, "animation project (.json)")->required();
  cmd->add_option("--fps", o->fps, "samples per second (default: the project's fps)");
  cmd->add_option("--out", o->out,
                  "output, written atomically: .bvh (the character's skeleton, each joint in its own channel "
                  "order) or .glb (the character, its skin and the clip)")
      ->required();
  cmd->add_option("--interpolation", o->interpolation,
                  ".glb tracks: cubicspline (samples with their velocities, default) or linear")
      ->check(CLI::IsMember({"cubicspline", "linear"}));
  cmd->callback([o] { run_bake(*o); });
}

}  // namespace marionette::cli
