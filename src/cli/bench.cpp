// In-process timing: a warm-up, then the median of many runs. Google Benchmarks in bench/ cover the same work.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/animation/channel_animation.hpp"
#include "marionette/animation/clip.hpp"
#include "marionette/animation/sampling.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/ik/ik_problems.hpp"
#include "marionette/ik/ik_solve_job.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/motion_database_file.hpp"
#include "marionette/motion_matching/matching_run.hpp"
#include "marionette/platform/simd_target.hpp"
#include "marionette/playback/animated_character.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skeleton/normalization.hpp"
#include "marionette/skinning/packed_skin.hpp"
#include "marionette/skinning/skinning_job.hpp"
#include "marionette/skinning/synthetic_skin.hpp"

namespace marionette::cli {
namespace {

// Median seconds of `run` over at least `min_seconds` and 11 samples, after a warm-up of a fifth of that.
template <class Run>
double median_seconds(Run&& run, double min_seconds) {
  using clock = std::chrono::steady_clock;
  const auto elapsed = [](clock::time_point since) {
    return std::chrono::duration<double>(clock::now() - since).count();
  };
  const auto warm = clock::now();
  while (elapsed(warm) < min_seconds / 5) run();
  std::vector<double> samples;
  const auto start = clock::now();
  while (samples.size() < 11 || elapsed(start) < min_seconds) {
    const auto t = clock::now();
    run();
    samples.push_back(elapsed(t));
  }
  return median(std::move(samples));
}

// What a figure was measured on, for every bench's JSON: the CPU, the SIMD target in force (MARIONETTE_SIMD,
// checked before any measuring), the threads used.
nlohmann::ordered_json measured_on(int threads) {
  if (const std::optional<std::string> error = simd_environment_error()) throw UsageError(*error);
  return {{"cpu", cpu_model()}, {"simd_target", simd_target_name(simd_target())}, {"threads", threads}};
}

void bench_parse(const std::string& file, double seconds) {
  const nlohmann::ordered_json machine = measured_on(1);
  const std::string text = read_file(file);
  std::size_t joints = 0;
  const double s = median_seconds([&] { joints += parse_bvh(text, file).skeleton.joint_count(); }, seconds);
  nlohmann::ordered_json out = {{"file", file},
                                {"bytes", text.size()},
                                {"median_ms", s * 1e3},
                                {"mb_per_s", static_cast<double>(text.size()) / 1e6 / s}};
  out.update(machine);
  print_json(out);
}

void bench_fk(const std::string& spec, double seconds) {
  const nlohmann::ordered_json machine = measured_on(1);
  const Character c = load_for_command(spec);
  const ChannelClip* clip = c.clips.empty() ? nullptr : c.clips[0].channels();
  if (clip == nullptr || clip->frame_count < 2)
    throw UsageError(fmt::format("bench fk: {} has no BVH clip of two or more frames", spec));
  const Skeleton& s = c.skeleton;
  const ChannelAnimation animation = ChannelAnimationBuilder{}(s, *clip);
  Pose pose(s.joint_count());
  std::vector<Transform> model(s.joint_count());
  // Times between frames, so every joint is interpolated; enough of them that one sample is well above the
  // clock's resolution.
  const int per_sample = std::max(256, animation.frame_count() - 1);
  std::vector<double> times(per_sample);
  for (int i = 0; i < per_sample; ++i) times[i] = (i % (animation.frame_count() - 1) + 0.37) * animation.frame_time();
  double checksum = 0.0;
  const auto sample_and_fk = [&] {
    for (double t : times) {
      ChannelSamplingJob{&animation, t, WrapMode::Clamp, &pose}.run();
      LocalToModelJob{&s, &pose, Transform::Identity(), model}.run();
      checksum += model.back().translation().x();
    }
  };
  const auto sample_only = [&] {
    for (double t : times) {
      ChannelSamplingJob{&animation, t, WrapMode::Clamp, &pose}.run();
      checksum += pose.translations.back().x();
    }
  };
  const double per_joint = 1e9 / (static_cast<double>(per_sample) * s.joint_count());
  const double total = median_seconds(sample_and_fk, seconds) * per_joint;
  const double sampling = median_seconds(sample_only, seconds) * per_joint;
  nlohmann::ordered_json out = {{"file", spec},
                                {"joints", s.joint_count()},
                                {"ns_per_joint", total},
                                {"sampling_ns_per_joint", sampling},
                                {"fk_ns_per_joint", total - sampling},
                                {"checksum", checksum != checksum ? 0.0 : 1.0}};
  out.update(machine);
  print_json(out);
}

struct SkinBenchOptions {
  std::string file;
  std::size_t vertices = 0;  // --synthetic
  int joints = 64;
  int influences = 4;
  std::string method = "lbs";
  int threads = 1;
  double seconds = 1.0;
};

// Median time of one SkinningJob per mesh, meshes[i] posed by matrices[i].
double skin_seconds(std::span<const SkinnedMesh> meshes, std::span<const std::vector<Transform>> matrices,
                    SkinningMethod method, int threads, double seconds) {
  const std::vector<PackedSkin> packed(meshes.begin(), meshes.end());
  std::vector<std::vector<Eigen::Vector3f>> positions, normals;
  for (const SkinnedMesh& mesh : meshes) {
    positions.emplace_back(mesh.vertex_count());
    normals.emplace_back(mesh.vertex_count());
  }
  std::vector<SkinningJob> jobs;
  for (std::size_t m = 0; m < meshes.size(); ++m)
    jobs.push_back({method, matrices[m], &packed[m], positions[m], normals[m], threads});
  return median_seconds(
      [&] {
        for (const SkinningJob& job : jobs) job.run();
      },
      seconds);
}

// The character's meshes posed half way through its first clip (the rest pose without clips).
void posed_meshes(const std::string& spec, std::vector<SkinnedMesh>& meshes,
                  std::vector<std::vector<Transform>>& matrices, int& joints, int& influences) {
  AnimatedCharacter posed(load_for_command(spec));
  const Character& c = posed.character();
  if (c.meshes.empty()) throw UsageError(fmt::format("bench skin: {} has no skinned meshes", spec));
  posed.update({0, posed.clip_duration(0) / 2, WrapMode::Clamp});
  joints = c.skeleton.joint_count();
  influences = 0;
  for (std::size_t m = 0; m < c.meshes.size(); ++m) {
    const std::span<const Transform> skinning = posed.skinning_matrices(m);
    matrices.emplace_back(skinning.begin(), skinning.end());
    influences = std::max(influences, c.meshes[m].influences_per_vertex);
  }
  meshes = c.meshes;
}

void bench_skin(const SkinBenchOptions& o) {
  const nlohmann::ordered_json machine = measured_on(o.threads);
  std::vector<SkinnedMesh> meshes;
  std::vector<std::vector<Transform>> matrices;
  int joints = o.joints, influences = o.influences;
  if (!o.file.empty()) {
    if (o.vertices != 0) throw UsageError("bench skin: give FILE or --synthetic VERTICES, not both");
    posed_meshes(o.file, meshes, matrices, joints, influences);
  } else {
    if (o.vertices == 0) throw UsageError("bench skin: give FILE or --synthetic VERTICES");
    if (o.influences > o.joints)
      throw UsageError(
          fmt::format("bench skin: {} influences need at least as many joints, not {}", o.influences, o.joints));
    // Random rigid joints and random weights: every vertex blends joints far apart in the palette.
    meshes = {synthetic_skinned_mesh(o.vertices, o.joints, o.influences, 1)};
    matrices = {random_rigid_transforms(o.joints, 2)};
  }
  const SkinningMethod method = o.method == "dqs" ? SkinningMethod::DualQuaternion : SkinningMethod::Linear;
  std::size_t vertices = 0;
  for (const SkinnedMesh& mesh : meshes) vertices += mesh.vertex_count();
  const double s = skin_seconds(meshes, matrices, method, o.threads, o.seconds);
  nlohmann::ordered_json out = {{"ns_per_vertex", s * 1e9 / static_cast<double>(vertices)},
                                {"vertices", vertices},
                                {"threads", o.threads},
                                {"method", o.method},
                                {"influences", influences},
                                {"joints", joints}};
  out.update(machine);
  print_json(out);
}

// One solve of `problem` from its start with a kept workspace (so nothing is allocated but the result):
// the median time, and the iterations it takes.
struct IkTiming {
  double seconds = 0.0;
  IkResult result;
};
IkTiming time_ik(const Skeleton& s, const ChannelLayout* layout, const IkProblem& problem, double tolerance,
                 double seconds) {
  IkWorkspace workspace;
  Pose out = problem.start;
  const IkSolveJob job = ik_problem_job(s, layout, problem, tolerance, workspace, out);
  IkTiming t;
  t.result = job.run();
  if (!t.result.valid) throw UsageError("bench ik: the problem does not validate");
  t.seconds = median_seconds([&] { job.run(); }, seconds);
  return t;
}

void bench_ik(const std::string& spec, double seconds) {
  const nlohmann::ordered_json machine = measured_on(1);
  const Character c = load_for_command(spec);
  const Skeleton& s = c.skeleton;
  Pose start = rest_pose(s);
  if (!c.clips.empty()) ClipPlayer(s, c.clips[0]).sample(c.clips[0].duration() / 2, WrapMode::Clamp, start);
  // 1 mm: the built-in character is in centimetres; other files are taken to be 1.75 m tall.
  std::vector<Transform> model(static_cast<std::size_t>(s.joint_count()));
  const Pose rest = rest_pose(s);
  LocalToModelJob{&s, &rest, Transform::Identity(), model}.run();
  const double height = skeleton_bounds(s, model).sizes().maxCoeff();
  const double millimetre = spec == "builtin:" ? 0.1 : height / 1750.0;
  IkProblem chain, body;
  try {
    chain = arm_chain_problem(s, c.layout(), start, 7, 1);
    body = full_body_problem(s, c.layout(), start, 2);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("bench ik: {}: {}", spec, e.what()));
  }
  // The chain runs to a tight tolerance so that one solve is many iterations: their mean is the figure.
  const IkTiming chain_time = time_ik(s, c.layout(), chain, 1e-9 * height, seconds);
  const IkTiming body_time = time_ik(s, c.layout(), body, millimetre, seconds);
  nlohmann::ordered_json out = {
      {"file", spec},
      {"chain_dofs", chain_time.result.degrees_of_freedom},
      {"chain_iterations", chain_time.result.iterations},
      {"us_per_iteration", chain_time.seconds * 1e6 / std::max(1, chain_time.result.iterations)},
      {"full_body_effectors", body.effectors.size()},
      {"full_body_dofs", body_time.result.degrees_of_freedom},
      {"full_body_tolerance", millimetre},
      {"full_body_iterations", body_time.result.iterations},
      {"full_body_converged", body_time.result.converged},
      {"full_body_ms", body_time.seconds * 1e3}};
  out.update(machine);
  print_json(out);
}

// Motion matching on a database: the searches the controller makes on the tour (matching_run.hpp), each timed
// alone by both methods (the median of five runs), and whole character updates.
void bench_match(const std::string& file, const std::string& weights_text) {
  constexpr int kRunsPerQuery = 5;
  const FeatureWeights weights = weights_option(weights_text);
  const nlohmann::ordered_json machine = measured_on(1);
  const MotionDatabase db = read_motion_database(file);
  const MatchingDatabase matching = prepare_matching_database(db, weights);
  const std::vector<MatchingInput> inputs = tour_inputs(60.0, static_cast<int>(db.styles.size()));
  const auto time = [](auto&& run) {
    const auto started = std::chrono::steady_clock::now();
    run();
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count();
  };
  const std::vector<MotionQuery> queries = recorded_queries(matching, inputs, 60.0);
  nlohmann::ordered_json out = {{"file", file},
                                {"frames", db.frame_count()},
                                {"weights", format_feature_weights(weights)},
                                {"searches", queries.size()}};
  for (const auto& [name, search] :
       {std::pair{"boxes_us", SearchMethod::Boxes}, std::pair{"brute_us", SearchMethod::BruteForce}}) {
    const SearchMethod method = search;  // a lambda may not capture a structured binding before C++20's fix
    // Each query's time is the median of a few runs, so that the 99th percentile is of the slow queries rather
    // than of the moments the machine was busy elsewhere.
    std::vector<double> times;
    MotionSearchResult result;
    for (const MotionQuery& q : queries) {
      std::vector<double> runs;
      for (int run = 0; run < kRunsPerQuery; ++run)
        runs.push_back(time([&] { MotionSearchJob{&matching.index, q, method, &result}.run(); }));
      times.push_back(percentile(std::move(runs), 0.5));
    }
    out[name] = {{"median", percentile(times, 0.5)}, {"p99", percentile(times, 0.99)}};
  }
  const MatchingOptions options;
  MatchingState state = start_matching(matching, Eigen::Vector3d::Zero(), 0.0);
  MatchingOutput output;
  std::vector<double> updates;
  for (const MatchingInput& in : inputs)
    updates.push_back(time([&] { MatchingUpdateJob{&matching, &options, in, 1.0 / 60.0, &state, &output}.run(); }));
  out["update_us"] = {{"median", percentile(updates, 0.5)}, {"p99", percentile(updates, 0.99)}};
  out.update(machine);
  print_json(out);
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Time the work in-process and print JSON (median of many runs)");
  bench->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  auto seconds = std::make_shared<double>(1.0);
  auto* parse = bench->add_subcommand("parse", "BVH text to skeleton and motion: {median_ms, mb_per_s}");
  parse->add_option("FILE", *file, "a .bvh file")->required()->check(CLI::ExistingFile);
  parse->add_option("--seconds", *seconds, "time to spend measuring (default 1)");
  parse->callback([file, seconds] { bench_parse(*file, *seconds); });
  auto* fk = bench->add_subcommand("fk", "Sampling between frames plus forward kinematics: {ns_per_joint}");
  fk->add_option("FILE", *file, "a .bvh file or builtin:")->required();
  fk->add_option("--seconds", *seconds, "time to spend measuring (default 1)");
  fk->callback([file, seconds] { bench_fk(*file, *seconds); });
  auto skin = std::make_shared<SkinBenchOptions>();
  auto* sk = bench->add_subcommand("skin", "Skinning positions and normals on the CPU: {ns_per_vertex, ...}");
  sk->add_option("FILE", skin->file, "a skinned character (its meshes, posed half way through its first clip)");
  sk->add_option("--synthetic", skin->vertices, "skin a random mesh of this many vertices")->check(CLI::PositiveNumber);
  sk->add_option("--joints", skin->joints, "joints of the synthetic mesh (default 64)")->check(CLI::Range(1, 65536));
  sk->add_option("--influences", skin->influences, "influences per vertex of the synthetic mesh (default 4)")
      ->check(CLI::Range(1, kMaxInfluences));
  sk->add_option("--method", skin->method, "lbs or dqs (default lbs)")->check(CLI::IsMember({"lbs", "dqs"}));
  sk->add_option("--threads", skin->threads, "at most this many threads (default 1)")->check(CLI::PositiveNumber);
  sk->add_option("--seconds", skin->seconds, "time to spend measuring (default 1)");
  sk->callback([skin] { bench_skin(*skin); });
  auto ik_file = std::make_shared<std::string>("builtin:");
  auto* ik = bench->add_subcommand(
      "ik", "Inverse kinematics: {us_per_iteration} on a ~20-DOF arm, {full_body_ms} for hands and feet to 1 mm");
  ik->add_option("FILE", *ik_file, "a humanoid .bvh file or builtin: (default)");
  ik->add_option("--seconds", *seconds, "time to spend measuring (default 1)");
  ik->callback([ik_file, seconds] { bench_ik(*ik_file, *seconds); });
  auto* match = bench->add_subcommand(
      "match",
      "Motion matching: {boxes_us, brute_us} per search on the tour's queries, {update_us} per character update");
  auto weights = std::make_shared<std::string>();
  match->add_option("DB", *file, "a database from `match build`")->required();
  match->add_option("--weights", *weights, kWeightsHelp);
  match->callback([file, weights] { bench_match(*file, *weights); });
}

}  // namespace marionette::cli
