// BVH parsing, ours against assimp's importer on the same files, side by side.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <benchmark/benchmark.h>

#include "marionette/animation/channel_animation.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/bvh/bvh_motion.hpp"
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

// The phases of ParseBvh on its own: the rows found (line breaks), the rows parsed by each row parser, and
// the header alone (the file cut after "Frame Time:", no rows).
std::string_view motion_rows(const std::string& text) {
  const std::size_t time = text.find("Frame Time:");
  return std::string_view(text).substr(text.find('\n', time) + 1);
}

void FindRows(benchmark::State& state, const char* relative) {
  const std::string path = data_file(relative);
  if (!std::filesystem::exists(path)) return state.SkipWithError("shared data not found");
  const std::string text = marionette::read_file(path);
  const std::string_view block = motion_rows(text);
  marionette::bvh_motion::Rows rows;
  for (auto _ : state) benchmark::DoNotOptimize(marionette::bvh_motion::find_rows(block, 1u << 30, rows));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * block.size()));
}

void ParseRows(benchmark::State& state, const char* relative, marionette::bvh_motion::RowParser parser) {
  const std::string path = data_file(relative);
  if (!std::filesystem::exists(path)) return state.SkipWithError("shared data not found");
  if (!marionette::bvh_motion::supported(parser)) return state.SkipWithError("this CPU lacks the instruction set");
  const std::string text = marionette::read_file(path);
  const std::string_view block = motion_rows(text);
  marionette::bvh_motion::Rows rows;
  marionette::bvh_motion::find_rows(block, 1u << 30, rows, parser);
  const std::size_t width = static_cast<std::size_t>(marionette::parse_bvh(text, path).motion.channel_count());
  std::vector<double> values(rows.begin.size() * width);
  for (auto _ : state) {
    if (!marionette::bvh_motion::parse_rows(block, rows, width, values.data(), parser))
      return state.SkipWithError("the row parser declined");
    benchmark::DoNotOptimize(values.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * block.size()));
}

void ParseHeader(benchmark::State& state, const char* relative) {
  const std::string path = data_file(relative);
  if (!std::filesystem::exists(path)) return state.SkipWithError("shared data not found");
  const std::string full = marionette::read_file(path);
  std::string text = full.substr(0, full.size() - motion_rows(full).size());
  const std::size_t frames = text.find("Frames:");
  text.replace(frames, text.find('\n', frames) - frames, "Frames: 0");
  for (auto _ : state) benchmark::DoNotOptimize(marionette::parse_bvh(text, path));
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
BENCHMARK_CAPTURE(FindRows, cmu_01_01, "bvh/cmu/01_01.bvh")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ParseRows, cmu_01_01_portable, "bvh/cmu/01_01.bvh", marionette::bvh_motion::RowParser::Portable)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ParseRows, cmu_01_01_sse41, "bvh/cmu/01_01.bvh", marionette::bvh_motion::RowParser::Sse41)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ParseRows, cmu_01_01_avx2, "bvh/cmu/01_01.bvh", marionette::bvh_motion::RowParser::Avx2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ParseRows, cmu_01_01_avx512, "bvh/cmu/01_01.bvh", marionette::bvh_motion::RowParser::Avx512)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ParseHeader, cmu_01_01, "bvh/cmu/01_01.bvh")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(LoadBvhWithTracks, cmu_01_01, "bvh/cmu/01_01.bvh")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(AssimpImportBvh, cmu_01_01, "bvh/cmu/01_01.bvh")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ParseBvh, boxing_toes, "bvh/misc/Boxing_Toes.bvh")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(AssimpImportBvh, boxing_toes, "bvh/misc/Boxing_Toes.bvh")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ParseBvh, bandai_dance, "bvh/misc/bandai/dataset-1_dance-short_normal_001.bvh")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(AssimpImportBvh, bandai_dance, "bvh/misc/bandai/dataset-1_dance-short_normal_001.bvh")
    ->Unit(benchmark::kMillisecond);
