// BVH parsing, ours against assimp's importer on the same files, side by side.
#include <filesystem>
#include <string>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <benchmark/benchmark.h>

#include "marionette/animation/channel_animation.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/io/file.hpp"

namespace {

std::string data_file(const char* relative) { return (std::filesystem::path(MARIONETTE_DATA_DIR) / relative).string(); }

void ParseBvh(benchmark::State& state, const char* relative) {
  const std::string path = data_file(relative);
  if (!std::filesystem::exists(path)) return state.SkipWithError("shared data not found");
  const std::string text = marionette::read_file(path);
  for (auto _ : state) benchmark::DoNotOptimize(marionette::parse_bvh(text, path));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

// Parsing plus building the quaternion tracks: what assimp's import also does.
void LoadBvhWithTracks(benchmark::State& state, const char* relative) {
  const std::string path = data_file(relative);
  if (!std::filesystem::exists(path)) return state.SkipWithError("shared data not found");
  const std::string text = marionette::read_file(path);
  for (auto _ : state) {
    const marionette::BvhFile bvh = marionette::parse_bvh(text, path);
    benchmark::DoNotOptimize(marionette::ChannelAnimationBuilder{}(bvh.skeleton, bvh.motion));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void AssimpImportBvh(benchmark::State& state, const char* relative) {
  const std::string path = data_file(relative);
  if (!std::filesystem::exists(path)) return state.SkipWithError("shared data not found");
  const std::string text = marionette::read_file(path);
  for (auto _ : state) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFileFromMemory(text.data(), text.size(), 0, "bvh");
    if (scene == nullptr) return state.SkipWithError(importer.GetErrorString());
    benchmark::DoNotOptimize(scene);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

}  // namespace

BENCHMARK_CAPTURE(ParseBvh, cmu_01_01, "bvh/cmu/01_01.bvh")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(LoadBvhWithTracks, cmu_01_01, "bvh/cmu/01_01.bvh")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(AssimpImportBvh, cmu_01_01, "bvh/cmu/01_01.bvh")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ParseBvh, boxing_toes, "bvh/misc/Boxing_Toes.bvh")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(AssimpImportBvh, boxing_toes, "bvh/misc/Boxing_Toes.bvh")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ParseBvh, bandai_dance, "bvh/misc/bandai/dataset-1_dance-short_normal_001.bvh")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(AssimpImportBvh, bandai_dance, "bvh/misc/bandai/dataset-1_dance-short_normal_001.bvh")
    ->Unit(benchmark::kMillisecond);
