// Sampling a clip between frames plus forward kinematics, per joint (ozz-animation's sampling plus
// local-to-model takes about 21 ns per joint on the project's 2-core machines).
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "marionette/animation/channel_animation.hpp"
#include "marionette/animation/bake.hpp"
#include "marionette/animation/pose_keys_animation.hpp"
#include "marionette/animation/retarget.hpp"
#include "marionette/animation/track_animation.hpp"
#include "marionette/animation/sampling.hpp"
#include "marionette/character/character.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace {

using namespace marionette;

enum class Work { Sampling, SamplingAndFk, EulerSamplingAndFk };

void Run(benchmark::State& state, const std::string& spec, Work work) {
  if (spec != "builtin:" && !std::filesystem::exists(spec)) return state.SkipWithError("shared data not found");
  const Character c = load_character(spec);
  const ChannelClip& clip = *c.clips[0].channels();
  const ChannelAnimation animation = ChannelAnimationBuilder{}(c.skeleton, clip);
  Pose pose(c.skeleton.joint_count());
  std::vector<double> row(static_cast<std::size_t>(clip.channel_count()));
  std::vector<Transform> model(c.skeleton.joint_count());
  const double step = animation.frame_time() * 1.37;  // lands between frames
  double time = 0.0;
  for (auto _ : state) {
    time += step;
    if (time > animation.duration()) time -= animation.duration();
    if (work == Work::EulerSamplingAndFk) {
      channel_row_at(c.skeleton, clip, time, WrapMode::Clamp, row);
      pose_from_channels(c.skeleton, clip.layout, row, pose);
    } else {
      ChannelSamplingJob{&animation, time, WrapMode::Clamp, &pose}.run();
    }
    if (work != Work::Sampling) LocalToModelJob{&c.skeleton, &pose, Transform::Identity(), model}.run();
    benchmark::DoNotOptimize(model.data());
    benchmark::DoNotOptimize(pose.rotations.data());
  }
  // Rate of (iterations x joints x 1e-9), inverted: nanoseconds per joint.
  state.counters["ns_per_joint"] =
      benchmark::Counter(static_cast<double>(state.iterations() * c.skeleton.joint_count()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Spline pose keys (one every 1/30 s, made from the clip) sampled between keys: the timeline's playback.
void RunPoseKeys(benchmark::State& state, const std::string& spec) {
  if (spec != "builtin:" && !std::filesystem::exists(spec)) return state.SkipWithError("shared data not found");
  const Character c = load_character(spec);
  const RawPoseKeys keys = keys_from_clip(c.skeleton, c.clips[0], 30.0, false);
  const PoseKeysAnimation animation = PoseKeysBuilder{}(c.skeleton, keys);
  Pose pose(c.skeleton.joint_count());
  const double step = 1.37 / keys.fps;
  double time = 0.0;
  for (auto _ : state) {
    time += step;
    if (time > keys.duration()) time -= keys.duration();
    PoseKeysSamplingJob{&animation, time, &pose}.run();
    benchmark::DoNotOptimize(pose.rotations.data());
  }
  state.counters["ns_per_joint"] =
      benchmark::Counter(static_cast<double>(state.iterations() * c.skeleton.joint_count()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Keyframe tracks sampled between keys: a glTF clip as read, a channel clip as one LINEAR key per frame
// (2752 keys per track on CMU 01_01) and pose keys baked to 30 fps CUBICSPLINE tracks.
enum class Tracks { AsRead, LinearFromChannels, CubicBaked };

void RunKeyframes(benchmark::State& state, const std::string& spec, Tracks tracks) {
  if (spec != "builtin:" && !std::filesystem::exists(spec)) return state.SkipWithError("shared data not found");
  const Character c = load_character(spec);
  const RawTrackClip clip = tracks == Tracks::AsRead ? *c.clips[0].tracks()
                            : tracks == Tracks::LinearFromChannels
                                ? tracks_from_channels(c.skeleton, *c.clips[0].channels())
                                : keys_to_track_clip(c.skeleton, keys_from_clip(c.skeleton, c.clips[0], 30.0, false),
                                                     30.0, TrackInterpolation::CubicSpline);
  const TrackAnimation animation = TrackAnimationBuilder{}(c.skeleton, clip);
  Pose pose(c.skeleton.joint_count());
  const double step = 1.37 / 30.0;
  double time = 0.0;
  for (auto _ : state) {
    time += step;
    if (time > clip.duration) time -= clip.duration;
    TrackSamplingJob{&animation, time, WrapMode::Clamp, &pose}.run();
    benchmark::DoNotOptimize(pose.rotations.data());
  }
  state.counters["ns_per_joint"] =
      benchmark::Counter(static_cast<double>(state.iterations() * c.skeleton.joint_count()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

const std::string kCmu = (std::filesystem::path(MARIONETTE_DATA_DIR) / "bvh/cmu/01_01.bvh").string();
const std::string kCesiumMan =
    (std::filesystem::path(MARIONETTE_DATA_DIR) / "skinned/gltf/CesiumMan/cesium_man.gltf").string();
const std::string kRobot = (std::filesystem::path(MARIONETTE_DATA_DIR) / "skinned/gltf/Robot/robot.glb").string();
const std::string kGeno = (std::filesystem::path(MARIONETTE_DATA_DIR) / "bvh/lafan1/Geno_bind.bvh").string();

}  // namespace

BENCHMARK_CAPTURE(Run, sampling_builtin, std::string("builtin:"), Work::Sampling);
BENCHMARK_CAPTURE(Run, sampling_fk_builtin, std::string("builtin:"), Work::SamplingAndFk);
BENCHMARK_CAPTURE(Run, sampling_cmu_01_01, kCmu, Work::Sampling);
BENCHMARK_CAPTURE(Run, sampling_fk_cmu_01_01, kCmu, Work::SamplingAndFk);
BENCHMARK_CAPTURE(Run, sampling_fk_geno_75_joints, kGeno, Work::SamplingAndFk);
BENCHMARK_CAPTURE(Run, euler_sampling_fk_cmu_01_01, kCmu, Work::EulerSamplingAndFk);
BENCHMARK_CAPTURE(RunPoseKeys, pose_keys_cmu_01_01, kCmu);
BENCHMARK_CAPTURE(RunKeyframes, keyframes_cesium_man, kCesiumMan, Tracks::AsRead);
BENCHMARK_CAPTURE(RunKeyframes, keyframes_robot_43_joints, kRobot, Tracks::AsRead);
BENCHMARK_CAPTURE(RunKeyframes, keyframes_linear_cmu_01_01, kCmu, Tracks::LinearFromChannels);
BENCHMARK_CAPTURE(RunKeyframes, keyframes_cubic_builtin, std::string("builtin:"), Tracks::CubicBaked);
