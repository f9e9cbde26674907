// `marionette retarget SOURCE --to TARGET --out OUT.bvh|OUT.glb`: a clip of one humanoid on another, through
// their humanoid maps (found, or read from --map / --target-map).
#include <optional>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/animation/bake.hpp"
#include "marionette/animation/limits.hpp"
#include "marionette/io/humanoid_map_file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/retarget/retarget_clip.hpp"

namespace marionette::cli {
namespace {

struct RetargetOptions {
  std::string source, target, out, clip, map, target_map;
  std::optional<int> reference_frame;
  bool no_contacts = false;
  bool hand_goals = false;
};

void run_retarget(const RetargetOptions& o) {
  require_extension("--out", o.out, {".bvh", ".glb"});
  const Character source = load_for_command(o.source);
  const Character target = load_for_command(o.target);
  const std::optional<int> chosen = select_clip(source, o.clip);
  if (!chosen) throw InputError(fmt::format("{}: expected a clip to retarget, found none", source.source));
  const Clip& clip = source.clips[static_cast<std::size_t>(*chosen)];
  const double fps = clip.channels() ? 1.0 / clip.channels()->frame_time : kKeyframedClipFps;
  const int joints = std::max(std::max(source.skeleton.joint_count(), target.skeleton.joint_count()), 1);
  if (!(clip.duration() * fps < kMaxBakedSamples) || (clip.duration() * fps + 2.0) * joints > kMaxBakedJointSamples)
    throw InputError(fmt::format("{}: expected at most {} frames and {} joint frames to retarget, found {} s at {} fps",
                                 source.source, kMaxBakedSamples, kMaxBakedJointSamples, clip.duration(), fps));
  std::optional<double> reference_time;
  if (o.reference_frame) {
    const int frames = baked_frame_count(clip.duration(), fps);
    if (*o.reference_frame < 0 || *o.reference_frame >= frames)
      throw UsageError(fmt::format("--reference-frame: expected a frame 0..{} of clip \"{}\", found {}", frames - 1,
                                   clip.name(), *o.reference_frame));
    reference_time = *o.reference_frame / fps;
  }
  const MappedHumanoid from = map_humanoid(source.skeleton, &clip, reference_time, o.map, source.source);
  const MappedHumanoid to = map_humanoid(target.skeleton, target.clips.empty() ? nullptr : &target.clips.front(),
                                         std::nullopt, o.target_map, target.source);
  const RetargetRig rig = build_retarget_rig({&source.skeleton, &from.map, &from.reference.pose, source.layout()},
                                             {&target.skeleton, &to.map, &to.reference.pose, target.layout()});
  const RetargetedFrames frames =
      retarget_clip(rig, clip, {.fps = fps, .plant_feet = !o.no_contacts, .hand_goals = o.hand_goals});

  write_motion_file(o.out, target, frames.keys, fps, TrackInterpolation::Linear);
  const auto count = [](const std::vector<char>& contact) { return std::count(contact.begin(), contact.end(), 1); };
  nlohmann::ordered_json summary;
  summary["out"] = o.out;
  summary["clip"] = clip.name();
  summary["frames"] = frames.keys.keys.size();
  summary["fps"] = fps;
  summary["leg_ratio"] = rig.leg_ratio;
  summary["contact_frames"] = {count(frames.contacts[0]), count(frames.contacts[1])};
  summary["planted"] = !o.no_contacts && (rig.target_feet[0] >= 0 || rig.target_feet[1] >= 0);
  summary["hand_goals"] = o.hand_goals && (rig.target_hands[0] >= 0 || rig.target_hands[1] >= 0);
  summary["arm_ratio"] = rig.arm_ratio;
  print_json(summary);
}

}  // namespace

void add_retarget_command(CLI::App& app) {
  auto o = std::make_shared<RetargetOptions>();
  auto* cmd = app.add_subcommand("retarget", "Play a clip of one humanoid (SOURCE) on another (--to TARGET)");
  cmd->add_option("SOURCE", o->source, "the character whose clip is retargeted (any file it reads, or builtin:)")
      ->required();
  cmd->add_option("--to", o->target, "the character the clip is retargeted to")->required();
  add_clip_option(*cmd, o->clip);
  cmd->add_option("--map", o->map, "SOURCE's humanoid map (JSON, as info --humanoid --json prints); default: found");
  cmd->add_option("--target-map", o->target_map, "TARGET's humanoid map; default: found");
  cmd->add_option("--reference-frame", o->reference_frame,
                  "the SOURCE frame that lines up with TARGET's rest pose (CMU clips hold a T-pose at 0); default: "
                  "SOURCE's rest pose");
  cmd->add_flag("--no-contacts", o->no_contacts, "do not plant the feet while the source's are on the ground");
  cmd->add_flag("--hand-goals", o->hand_goals,
                "draw each hand by IK to the source's, relative to the upper arm and scaled by the arms' lengths");
  cmd->add_option("--out", o->out,
                  "output, written atomically: .bvh (TARGET's skeleton with the new motion) or .glb (TARGET, its "
                  "skin and the new clip)")
      ->required();
  cmd->callback([o] { run_retarget(*o); });
}

}  // namespace marionette::cli
