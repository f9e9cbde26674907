// Landmarks fitted onto the built-in character (22 joints), per frame (goal: at most 1 ms): synthetic landmarks
// of its walk moving forward (4 loops, 268 frames at 30 fps, noise as in tests/capture), seen 3.5 m away at 30
// degrees, fitted whole by LandmarkFitJob (the One Euro filter, IK per frame, ground, contacts and locked feet),
// from world landmarks and from 2D points alone, without a prior and with a PCA prior learned on the walk.
// World landmarks include choosing the body's facing and the limbs' depth signs (limb_depth.hpp).
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "marionette/capture/landmark_fit.hpp"
#include "marionette/capture/synthetic_landmarks.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/pose_prior/learn_pose_prior.hpp"
#include "marionette/pose_prior/style_prior.hpp"

namespace {

using namespace marionette;

void Fit(benchmark::State& state, bool world, bool with_prior, bool resolve = true) {
  const Character character = builtin_character();
  const HumanoidReference reference =
      find_humanoid_reference(character.skeleton, &character.clips.front(), std::nullopt);
  const LandmarkFitRig rig =
      build_landmark_fit_rig(character.skeleton, character.layout(), reference.detection.map, reference.pose);
  const std::vector<Pose> loop = clip_poses(character.skeleton, character.clips.front(), 30.0);
  std::vector<Pose> poses;
  for (int k = 0; k < 4; ++k)
    for (const Pose& p : loop) {
      poses.push_back(p);
      poses.back().translations[0] += 4.0 * static_cast<double>(poses.size()) * rig.body.col(2);  // 1.2 m/s
    }
  SyntheticView view;
  view.camera = {640, 480, kDefaultVerticalFovDegrees};
  view.target = poses[poses.size() / 2].translations[0];
  view.position = view.target + 350.0 * (0.87 * rig.body.col(2) + 0.5 * rig.body.col(0));
  const SyntheticNoise noise{.world_offset_metres = 0.015,
                             .world_jitter_metres = 0.01,
                             .image_offset_pixels = 2.0,
                             .image_jitter_pixels = 1.5,
                             .seed = 1};
  const LandmarkSequence landmarks = synthetic_landmarks(rig, poses, 30.0, view, noise, 100.0, world);

  const TrainingClip walk{"walk", &character.skeleton, &character.clips.front()};
  PosePriorOptions prior_options;
  prior_options.kind = PoseModelKind::Pca;
  const PosePrior pca = learn_pose_prior_from_clips(std::span(&walk, 1), prior_options);
  const WeightedPosePrior weighted{&pca, 1.0};
  const std::unique_ptr<StylePrior> prior =
      make_style_prior(character.skeleton, &character.clips.front(), std::span(&weighted, 1));

  LandmarkFitOptions options;
  options.input = world ? LandmarkInput::Automatic : LandmarkInput::Image;
  if (with_prior) options.prior = prior.get();
  options.resolve_facing = options.resolve_depth = resolve;
  LandmarkFitResult result;
  for (auto _ : state) {
    LandmarkFitJob{&rig, &landmarks, options, &result}.run();
    benchmark::DoNotOptimize(result.poses.data());
  }
  const auto frames = static_cast<double>(landmarks.frames.size());
  state.counters["frames"] = frames;
  state.counters["per_frame"] =
      benchmark::Counter(frames, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK_CAPTURE(Fit, world_landmarks, true, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Fit, world_landmarks_pca_prior, true, true)->Unit(benchmark::kMillisecond);
// The same without choosing the body's facing and the limbs' depth signs over the clip (capture --no-resolve).
BENCHMARK_CAPTURE(Fit, world_landmarks_no_resolve, true, false, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Fit, image_2d_only, false, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Fit, image_2d_only_pca_prior, false, true)->Unit(benchmark::kMillisecond);
