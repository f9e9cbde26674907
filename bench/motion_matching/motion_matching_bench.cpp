// Motion matching on the database of the three Bandai folders, mirrored, at 60 fps (about 173 000 frames):
// building it (goal: under 10 s), one search by the bounding boxes and by brute force (goal: 50 us median and
// 200 us at the 99th percentile for the boxes), and a whole character update (goal: 100 us median). The
// searches are the ones the controller makes on the tour of matching_run.hpp, with their real cost to beat;
// each is timed alone, so the medians and 99th percentiles are of single searches.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "marionette/character/character.hpp"
#include "marionette/motion_matching/matching_run.hpp"

namespace {

using namespace marionette;

const std::filesystem::path kBvh = std::filesystem::path(MARIONETTE_DATA_DIR) / "bvh";

MotionDatabase build_database() {
  std::vector<std::filesystem::path> files;
  for (const char* folder : {"bandai-locomotion", "bandai-styles", "bandai-standing"})
    for (const auto& entry : std::filesystem::directory_iterator(kBvh / folder)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<Character> characters;
  characters.reserve(files.size());
  std::vector<DatabaseClip> clips;
  for (const auto& file : files) {
    characters.push_back(load_character(file.string()));
    clips.push_back({file.stem().string(), &characters.back().skeleton, &characters.back().clips.front()});
  }
  return build_motion_database(clips, {.fps = 60.0, .mirror = true});
}

const MatchingDatabase* matching() {
  static const MotionDatabase db = build_database();
  static const MatchingDatabase prepared = prepare_matching_database(db, {});
  return &prepared;
}

void report(benchmark::State& state, const std::vector<double>& microseconds) {
  state.counters["median_us"] = percentile(microseconds, 0.5);
  state.counters["p99_us"] = percentile(microseconds, 0.99);
}

void BM_BuildDatabase(benchmark::State& state) {
  if (!std::filesystem::is_directory(kBvh)) return state.SkipWithError("shared data not found");
  for (auto _ : state) {
    const MotionDatabase db = build_database();
    state.counters["frames"] = db.frame_count();
  }
}
BENCHMARK(BM_BuildDatabase)->Iterations(1)->Unit(benchmark::kSecond);

void BM_Search(benchmark::State& state, SearchMethod method) {
  if (!std::filesystem::is_directory(kBvh)) return state.SkipWithError("shared data not found");
  const MatchingDatabase& db = *matching();
  // The tour's queries, searched at every frame so that there are many.
  static const std::vector<MotionQuery> queries =
      recorded_queries(db, tour_inputs(60.0, static_cast<int>(db.database->styles.size())), 60.0);
  std::vector<double> times;
  std::size_t next = 0;
  MotionSearchResult result;
  for (auto _ : state) {
    const auto started = std::chrono::steady_clock::now();
    MotionSearchJob{&db.index, queries[next], method, &result}.run();
    benchmark::DoNotOptimize(result);
    times.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count());
    next = (next + 1) % queries.size();
  }
  report(state, times);
  state.counters["frames"] = db.index.frame_count;
}
BENCHMARK_CAPTURE(BM_Search, boxes, SearchMethod::Boxes)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Search, brute, SearchMethod::BruteForce)->Unit(benchmark::kMicrosecond);

// One whole update: controller, the search every 0.1 s (amortised), inertialization, FK, foot locking.
void BM_Update(benchmark::State& state) {
  if (!std::filesystem::is_directory(kBvh)) return state.SkipWithError("shared data not found");
  const MatchingDatabase& db = *matching();
  const MatchingOptions options;
  const std::vector<MatchingInput> inputs = tour_inputs(60.0, static_cast<int>(db.database->styles.size()));
  MatchingState matching_state = start_matching(db, Eigen::Vector3d::Zero(), 0.0);
  MatchingOutput output;
  std::vector<double> times;
  std::size_t next = 0;
  for (auto _ : state) {
    const auto started = std::chrono::steady_clock::now();
    MatchingUpdateJob{&db, &options, inputs[next], 1.0 / 60.0, &matching_state, &output}.run();
    benchmark::DoNotOptimize(output.model.data());
    times.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count());
    if (++next == inputs.size()) next = 0, matching_state = start_matching(db, Eigen::Vector3d::Zero(), 0.0);
  }
  report(state, times);
}
BENCHMARK(BM_Update)->Unit(benchmark::kMicrosecond);

}  // namespace
