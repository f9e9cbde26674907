// Skinning a synthetic mesh (random rigid joint transforms, random normalised weights, 64 joints), positions
// and normals: the fast job by SIMD target, method and thread count, side by side with the plain Eigen loop
// built for the same instruction set, and the double-precision reference. `marionette bench skin --synthetic
// ...` times the same work.
#include <array>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <benchmark/benchmark.h>

#include "marionette/platform/simd_target.hpp"
#include "marionette/skinning/packed_skin.hpp"
#include "marionette/skinning/reference_skinning.hpp"
#include "marionette/skinning/skinning_job.hpp"
#include "marionette/skinning/synthetic_skin.hpp"
#include "plain_skinning.hpp"

namespace marionette {
namespace {

constexpr int kJoints = 64;

struct Scene {
  SkinnedMesh mesh;
  PackedSkin packed;
  std::vector<Transform> matrices;
  std::vector<float> float_matrices;  // the plain loop's: 12 per joint, column by column
};

const Scene& scene(std::size_t vertices, int influences) {
  static std::map<std::tuple<std::size_t, int>, std::unique_ptr<Scene>> scenes;
  auto& s = scenes[{vertices, influences}];
  if (!s) {
    SkinnedMesh mesh = synthetic_skinned_mesh(vertices, kJoints, influences, 1);
    PackedSkin packed(mesh);
    std::vector<Transform> matrices = random_rigid_transforms(kJoints, 2);
    std::vector<float> float_matrices(12 * matrices.size());
    for (std::size_t j = 0; j < matrices.size(); ++j)
      Eigen::Map<Eigen::Matrix<float, 3, 4>>{&float_matrices[12 * j]} = matrices[j].matrix().cast<float>();
    s.reset(new Scene{std::move(mesh), std::move(packed), std::move(matrices), std::move(float_matrices)});
  }
  return *s;
}

// Runs `skin` (which writes `positions`) for every iteration, printed as time_per_vertex=1.23ns.
template <class Skin, class Point>
void time_per_vertex(benchmark::State& state, std::vector<Point>& positions, Skin&& skin) {
  for (auto _ : state) {
    skin();
    benchmark::DoNotOptimize(positions.data());
    benchmark::ClobberMemory();
  }
  state.counters["time_per_vertex"] =
      benchmark::Counter(static_cast<double>(positions.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Runs `state` under `target`, or skips it where this CPU lacks it.
bool force_target(benchmark::State& state, SimdTarget target) {
  if (set_simd_target(target) == target) return true;
  state.SkipWithError("this CPU lacks the instruction set");
  return false;
}

// Args: vertices, influences, threads.
void BM_Skin(benchmark::State& state, SimdTarget target, SkinningMethod method) {
  if (!force_target(state, target)) return;
  const auto vertices = static_cast<std::size_t>(state.range(0));
  const Scene& s = scene(vertices, static_cast<int>(state.range(1)));
  std::vector<Eigen::Vector3f> positions(vertices), normals(vertices);
  const SkinningJob job{method, s.matrices, &s.packed, positions, normals, static_cast<int>(state.range(2))};
  time_per_vertex(state, positions, [&] { job.run(); });
}

// Args: vertices, influences, threads (1).
void BM_Plain(benchmark::State& state, SimdTarget target, void (*plain)(const bench::PlainSkin&)) {
  if (!cpu_supports(target)) return state.SkipWithError("this CPU lacks the instruction set");
  const auto vertices = static_cast<std::size_t>(state.range(0));
  const Scene& s = scene(vertices, static_cast<int>(state.range(1)));
  std::vector<Eigen::Vector3f> positions(vertices), normals(vertices);
  const bench::PlainSkin skin{vertices,
                              s.mesh.influences_per_vertex,
                              s.mesh.positions.data()->data(),
                              s.mesh.normals.data()->data(),
                              s.mesh.joints.data(),
                              s.mesh.weights.data(),
                              s.float_matrices.data(),
                              positions.data()->data(),
                              normals.data()->data()};
  time_per_vertex(state, positions, [&] { plain(skin); });
}

// Args: vertices, influences.
template <SkinningMethod kMethod>
void BM_Reference(benchmark::State& state) {
  const auto vertices = static_cast<std::size_t>(state.range(0));
  const Scene& s = scene(vertices, static_cast<int>(state.range(1)));
  std::vector<Eigen::Vector3d> positions(vertices), normals(vertices);
  time_per_vertex(state, positions, [&] { reference_skinning(kMethod, s.mesh, s.matrices, positions, normals); });
}

// 100 000 vertices stream from memory (48 bytes in, 24 out each); 10 000 stay in the core's cache. The plain
// loop has no threads.
void Cases(benchmark::internal::Benchmark* b, bool threaded) {
  b->ArgNames({"vertices", "influences", "threads"})->Args({100000, 4, 1});
  if (threaded) b->Args({100000, 4, 2});
  b->Args({10000, 4, 1})->Args({100000, 1, 1})->Args({100000, 8, 1})->UseRealTime()->Unit(benchmark::kMicrosecond);
}
void SkinCases(benchmark::internal::Benchmark* b) { Cases(b, true); }
void PlainCases(benchmark::internal::Benchmark* b) { Cases(b, false); }

// lbs/avx2/..., plain/avx2/...: each target beside the plain loop built for its instruction set.
const bool kRegistered = [] {
  using bench::plain_skinning_avx2, bench::plain_skinning_avx512, bench::plain_skinning_sse4;
  const std::array<void (*)(const bench::PlainSkin&), 4> kPlain = {nullptr, plain_skinning_sse4, plain_skinning_avx2,
                                                                   plain_skinning_avx512};
  for (const SimdTarget target : kSimdTargets) {
    const std::string name(simd_target_name(target));
    benchmark::RegisterBenchmark(("lbs/" + name).c_str(), BM_Skin, target, SkinningMethod::Linear)->Apply(SkinCases);
    benchmark::RegisterBenchmark(("dqs/" + name).c_str(), BM_Skin, target, SkinningMethod::DualQuaternion)
        ->Apply(SkinCases);
    if (const auto plain = kPlain[static_cast<int>(target)])
      benchmark::RegisterBenchmark(("plain/" + name).c_str(), BM_Plain, target, plain)->Apply(PlainCases);
  }
  return true;
}();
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
