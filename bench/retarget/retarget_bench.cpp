// One retargeted frame onto the built-in character (22 joints), with the feet planted by inverse kinematics
// where the source's are in contact (target: at most 20 us), with the hands' goals too, and without planting. The
// frames are the clip's own, in order, each with the plants retarget_clip would give it.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "marionette/character/character.hpp"
#include "marionette/retarget/retarget_clip.hpp"

namespace {

using namespace marionette;

void Run(benchmark::State& state, const std::string& source_spec, bool planted_frames, bool hand_goals) {
  if (!std::filesystem::exists(source_spec)) return state.SkipWithError("shared data not found");
  const Character source = load_character(source_spec);
  const Character target = load_character("builtin:");
  const Clip& clip = source.clips.front();
  const HumanoidReference from = find_humanoid_reference(source.skeleton, &clip, std::nullopt);
  const HumanoidReference to = find_humanoid_reference(target.skeleton, &target.clips.front(), std::nullopt);
  const RetargetRig rig = build_retarget_rig({&source.skeleton, &from.detection.map, &from.pose, source.layout()},
                                             {&target.skeleton, &to.detection.map, &to.pose, target.layout()});
  const double fps = 1.0 / clip.channels()->frame_time;
  const RetargetedFrames retargeted = retarget_clip(rig, clip, {.fps = fps});

  // The source poses and the plants of the frames measured: those with a foot in contact, or all of them.
  const ClipPlayer player(source.skeleton, clip);
  std::vector<Pose> poses;
  std::vector<std::array<FootPlant, 2>> plants;
  RetargetWorkspace workspace;
  Pose out(target.skeleton.joint_count());
  std::array<FootPlant, 2> held;
  for (std::size_t f = 0; f < retargeted.keys.keys.size(); ++f) {
    Pose pose(source.skeleton.joint_count());
    player.sample(static_cast<double>(f) / fps, WrapMode::Clamp, pose);
    RetargetJob{&rig, &pose, {}, &workspace, &out}.run();
    for (int side = 0; side < 2; ++side) {
      const bool contact = retargeted.contacts[side][f] != 0;
      if (contact && !held[side].planted)
        held[side].position = workspace.target_model[rig.target_feet[side]].translation();
      held[side].planted = contact;
    }
    if (planted_frames && !held[0].planted && !held[1].planted) continue;
    poses.push_back(std::move(pose));
    plants.push_back(planted_frames ? held : std::array<FootPlant, 2>{});
  }
  std::size_t f = 0;
  for (auto _ : state) {
    RetargetJob{&rig, &poses[f], plants[f], &workspace, &out, hand_goals}.run();
    benchmark::DoNotOptimize(out.rotations.data());
    f = f + 1 < poses.size() ? f + 1 : 0;
  }
  state.counters["frames"] = static_cast<double>(poses.size());
  state.counters["target_joints"] = target.skeleton.joint_count();
}

const std::filesystem::path kData = MARIONETTE_DATA_DIR;
const std::string kCmu = (kData / "bvh/cmu/01_01.bvh").string();
const std::string kBandai = (kData / "bvh/bandai-locomotion/dataset-2_walk_normal_001.bvh").string();

}  // namespace

BENCHMARK_CAPTURE(Run, cmu_01_01_to_builtin_contact_ik, kCmu, true, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Run, cmu_01_01_to_builtin_contact_ik_hand_goals, kCmu, true, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Run, cmu_01_01_to_builtin_no_contacts, kCmu, false, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Run, bandai_walk_to_builtin_contact_ik, kBandai, true, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Run, bandai_walk_to_builtin_contact_ik_hand_goals, kBandai, true, true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Run, bandai_walk_to_builtin_no_contacts, kBandai, false, false)->Unit(benchmark::kMicrosecond);
