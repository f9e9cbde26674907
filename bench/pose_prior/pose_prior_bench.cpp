#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "marionette/character/character.hpp"
#include "marionette/ik/ik_solve_job.hpp"
#include "marionette/pose_prior/learn_pose_prior.hpp"
#include "marionette/pose_prior/style_prior.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

const std::filesystem::path kStyles = std::filesystem::path(MARIONETTE_DATA_DIR) / "bvh" / "bandai-styles";

// The "old" style's clips but walk_002, the prior learned on them, and walk_002's poses to solve for.
struct Setup {
  std::vector<Character> training;
  Character held_out;
  HumanoidReference reference;
  std::vector<Pose> frames;
  std::vector<TrainingClip> clips;

  Setup() {
    for (const char* motion : {"dash", "run", "walk-back", "walk-left", "walk-right", "walk"})
      training.push_back(load_character((kStyles / (std::string("dataset-1_") + motion + "_old_001.bvh")).string()));
    for (const Character& c : training) clips.push_back({c.source, &c.skeleton, &c.clips.front()});
    held_out = load_character((kStyles / "dataset-1_walk_old_002.bvh").string());
    reference = find_humanoid_reference(training.front().skeleton, &training.front().clips.front(), std::nullopt);
    frames = clip_poses(held_out.skeleton, held_out.clips.front(), 30.0);
  }
  PosePrior learn(PoseModelKind kind, int active = PosePriorOptions{}.active) const {
    PosePriorOptions options;
    options.kind = kind;
    options.active = active;
    return learn_pose_prior_from_clips(clips, options);
  }
  // Learned once per process: Google Benchmark calls a benchmark several times while it sizes the run.
  const PosePrior& learned(PoseModelKind kind, int active) {
    std::unique_ptr<PosePrior>& prior = priors[{kind, active}];
    if (!prior) prior = std::make_unique<PosePrior>(learn(kind, active));
    return *prior;
  }
  std::map<std::pair<PoseModelKind, int>, std::unique_ptr<PosePrior>> priors;
};

Setup& setup() {
  static Setup s;
  return s;
}

// Frame f's hands and feet as targets, solved from frame f - 1 (the drag of an interactive session moves
// about as far per solve). Arguments: the prior on (1) or off (0); the GPLVM's active poses per part (0: the default).
void solve_with_prior(benchmark::State& state, PoseModelKind kind) {
  if (!std::filesystem::is_directory(kStyles)) return state.SkipWithError("shared data not found");
  Setup& s = setup();
  const PosePrior& prior =
      s.learned(kind, state.range(1) > 0 ? static_cast<int>(state.range(1)) : PosePriorOptions{}.active);
  const WeightedPosePrior parts[] = {{&prior, 1.0}};
  const StylePrior style(s.held_out.skeleton, s.reference.pose, &s.reference.detection.map, parts);
  const Skeleton& skeleton = s.held_out.skeleton;
  std::vector<int> joints;
  for (const char* name : {"Hand_L", "Hand_R", "Foot_L", "Foot_R"}) joints.push_back(*skeleton.find(name));
  std::vector<Transform> model(static_cast<std::size_t>(skeleton.joint_count()));
  IkWorkspace workspace;
  Pose output;
  std::size_t f = 1;
  double prior_steps = 0, ik_steps = 0, solves = 0;
  for (auto _ : state) {
    state.PauseTiming();
    LocalToModelJob{&skeleton, &s.frames[f], Transform::Identity(), model}.run();
    std::vector<IkEffector> effectors;
    for (int j : joints) effectors.push_back({j, model[static_cast<std::size_t>(j)].translation(), 1.0});
    state.ResumeTiming();
    IkSolveJob job;
    job.skeleton = &skeleton;
    job.layout = s.held_out.layout();
    job.start = &s.frames[f - 1];
    job.effectors = effectors;
    job.prior = state.range(0) != 0 ? &style : nullptr;
    job.options.solve_root_translation = true;
    job.workspace = &workspace;
    job.output = &output;
    const IkResult result = job.run();
    prior_steps += result.prior_iterations;
    ik_steps += result.iterations;
    ++solves;
    f = f + 1 < s.frames.size() ? f + 1 : 1;
  }
  state.counters["prior_steps"] = prior_steps / solves;
  state.counters["ik_steps"] = ik_steps / solves;
}

void BM_StyleIk_Pca(benchmark::State& state) { solve_with_prior(state, PoseModelKind::Pca); }
void BM_StyleIk_Gplvm(benchmark::State& state) { solve_with_prior(state, PoseModelKind::Gplvm); }
BENCHMARK(BM_StyleIk_Pca)->Args({1, 0})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StyleIk_Gplvm)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({1, 150})
    ->ArgNames({"prior", "active"})
    ->Unit(benchmark::kMicrosecond);

void BM_LearnGplvm(benchmark::State& state) {
  if (!std::filesystem::is_directory(kStyles)) return state.SkipWithError("shared data not found");
  for (auto _ : state) benchmark::DoNotOptimize(setup().learn(PoseModelKind::Gplvm, static_cast<int>(state.range(0))));
}
BENCHMARK(BM_LearnGplvm)->Arg(PosePriorOptions{}.active)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace marionette
