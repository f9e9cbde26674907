// Inverse kinematics: one damped-least-squares iteration on a ~20-DOF arm (target: at most 5 us), and a
// full-body solve, hands and feet to 1 mm with the root free (target: at most 0.5 ms).
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "marionette/animation/clip.hpp"
#include "marionette/character/character.hpp"
#include "marionette/ik/ik_problems.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skeleton/normalization.hpp"

namespace {

using namespace marionette;

enum class Problem { Arm, FullBody };

void Run(benchmark::State& state, const std::string& spec, Problem kind) {
  if (spec != "builtin:" && !std::filesystem::exists(spec)) return state.SkipWithError("shared data not found");
  const Character c = load_character(spec);
  const Skeleton& s = c.skeleton;
  Pose start = rest_pose(s);
  if (!c.clips.empty()) ClipPlayer(s, c.clips[0]).sample(c.clips[0].duration() / 2, WrapMode::Clamp, start);
  const Pose rest = rest_pose(s);
  std::vector<Transform> model(static_cast<std::size_t>(s.joint_count()));
  LocalToModelJob{&s, &rest, Transform::Identity(), model}.run();
  const double height = skeleton_bounds(s, model).sizes().maxCoeff();
  const IkProblem problem =
      kind == Problem::Arm ? arm_chain_problem(s, c.layout(), start, 7, 1) : full_body_problem(s, c.layout(), start, 2);
  IkWorkspace workspace;
  Pose out = start;
  // The arm to a tight tolerance, so a solve is many iterations; the body to 1 mm (centimetres for the
  // built-in character, else taken as 1.75 m tall).
  const double tolerance = kind == Problem::Arm ? 1e-9 * height : (spec == "builtin:" ? 0.1 : height / 1750.0);
  const IkSolveJob job = ik_problem_job(s, c.layout(), problem, tolerance, workspace, out);
  IkResult result;
  for (auto _ : state) {
    result = job.run();
    benchmark::DoNotOptimize(out.rotations.data());
  }
  state.counters["dofs"] = result.degrees_of_freedom;
  state.counters["iterations"] = result.iterations;
  state.counters["converged"] = result.converged ? 1 : 0;
  if (kind == Problem::Arm)
    // Seconds per solver iteration (shown with an SI prefix: 1.9u is 1.9 microseconds).
    state.counters["per_iteration"] = benchmark::Counter(static_cast<double>(state.iterations()) * result.iterations,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

const std::string kCmu = (std::filesystem::path(MARIONETTE_DATA_DIR) / "bvh/cmu/01_01.bvh").string();

}  // namespace

BENCHMARK_CAPTURE(Run, arm_21_dofs_builtin, std::string("builtin:"), Problem::Arm)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Run, full_body_builtin, std::string("builtin:"), Problem::FullBody)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Run, arm_cmu_01_01, kCmu, Problem::Arm)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Run, full_body_cmu_01_01, kCmu, Problem::FullBody)->Unit(benchmark::kMicrosecond);
