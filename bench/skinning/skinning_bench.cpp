// Skinning a synthetic mesh (random rigid joint transforms, random normalised weights, 64 joints), positions
// and normals: the fast job by method and thread count, and the double-precision reference for comparison.
// `marionette bench skin --synthetic ...` times the same work.
#include <map>
#include <memory>
#include <tuple>
#include <vector>

#include <benchmark/benchmark.h>

#include "marionette/skinning/packed_skin.hpp"
#include "marionette/skinning/reference_skinning.hpp"
#include "marionette/skinning/skinning_job.hpp"
#include "marionette/skinning/synthetic_skin.hpp"

namespace marionette {
namespace {

constexpr int kJoints = 64;

struct Scene {
  SkinnedMesh mesh;
  PackedSkin packed;
  std::vector<Transform> matrices;
};

const Scene& scene(std::size_t vertices, int influences) {
  static std::map<std::tuple<std::size_t, int>, std::unique_ptr<Scene>> scenes;
  auto& s = scenes[{vertices, influences}];
  if (!s) {
    SkinnedMesh mesh = synthetic_skinned_mesh(vertices, kJoints, influences, 1);
    PackedSkin packed(mesh);
    s.reset(new Scene{std::move(mesh), std::move(packed), random_rigid_transforms(kJoints, 2)});
  }
  return *s;
}

// Printed as time_per_vertex=1.23ns.
void report(benchmark::State& state, std::size_t vertices) {
  state.counters["time_per_vertex"] =
      benchmark::Counter(static_cast<double>(vertices),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Args: vertices, influences, threads.
template <SkinningMethod kMethod>
void BM_Skin(benchmark::State& state) {
  const auto vertices = static_cast<std::size_t>(state.range(0));
  const Scene& s = scene(vertices, static_cast<int>(state.range(1)));
  std::vector<Eigen::Vector3f> positions(vertices), normals(vertices);
  const SkinningJob job{kMethod, s.matrices, &s.packed, positions, normals, static_cast<int>(state.range(2))};
  for (auto _ : state) {
    job.run();
    benchmark::DoNotOptimize(positions.data());
    benchmark::ClobberMemory();
  }
  report(state, vertices);
}

// Args: vertices, influences.
template <SkinningMethod kMethod>
void BM_Reference(benchmark::State& state) {
  const auto vertices = static_cast<std::size_t>(state.range(0));
  const Scene& s = scene(vertices, static_cast<int>(state.range(1)));
  std::vector<Eigen::Vector3d> positions(vertices), normals(vertices);
  for (auto _ : state) {
    reference_skinning(kMethod, s.mesh, s.matrices, positions, normals);
    benchmark::DoNotOptimize(positions.data());
    benchmark::ClobberMemory();
  }
  report(state, vertices);
}

// 100 000 vertices stream from memory (48 bytes in, 24 out each); 10 000 stay in the core's cache.
void SkinCases(benchmark::internal::Benchmark* b) {
  b->ArgNames({"vertices", "influences", "threads"})
      ->Args({100000, 4, 1})
      ->Args({100000, 4, 2})
      ->Args({10000, 4, 1})
      ->Args({100000, 1, 1})
      ->Args({100000, 8, 1})
      ->UseRealTime()
      ->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_Skin<SkinningMethod::Linear>)->Apply(SkinCases);
BENCHMARK(BM_Skin<SkinningMethod::DualQuaternion>)->Apply(SkinCases);
BENCHMARK(BM_Reference<SkinningMethod::Linear>)
    ->ArgNames({"vertices", "influences"})
    ->Args({100000, 4})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Reference<SkinningMethod::DualQuaternion>)
    ->ArgNames({"vertices", "influences"})
    ->Args({100000, 4})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace marionette
