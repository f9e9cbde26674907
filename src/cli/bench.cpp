// In-process timing: a warm-up, then the median of many runs. Google Benchmarks in bench/ cover the same work.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/animation/animation.hpp"
#include "marionette/animation/sampling.hpp"
#include "marionette/io/bvh.hpp"
#include "marionette/io/file.hpp"
#include "marionette/skeleton/local_to_model.hpp"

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
  std::nth_element(samples.begin(), samples.begin() + samples.size() / 2, samples.end());
  return samples[samples.size() / 2];
}

void bench_parse(const std::string& file, double seconds) {
  const std::string text = read_file(file);
  std::size_t joints = 0;
  const double s = median_seconds([&] { joints += parse_bvh(text, file).skeleton.joint_count(); }, seconds);
  nlohmann::ordered_json out = {{"file", file},
                                {"bytes", text.size()},
                                {"median_ms", s * 1e3},
                                {"mb_per_s", static_cast<double>(text.size()) / 1e6 / s}};
  fmt::print("{}\n", out.dump());
}

void bench_fk(const std::string& spec, double seconds) {
  const Character c = load_for_command(spec);
  const ChannelClip* clip = c.clips.empty() ? nullptr : c.clips[0].channels();
  if (clip == nullptr || clip->frame_count < 2)
    throw UsageError(fmt::format("bench fk: {} has no BVH clip of two or more frames", spec));
  const Skeleton& s = c.skeleton;
  const Animation animation(s, *clip);
  Pose pose(s.joint_count());
  std::vector<Transform> model(s.joint_count());
  // Times between frames, so every joint is interpolated; enough of them that one sample is well above the
  // clock's resolution.
  const int per_sample = std::max(256, animation.frame_count() - 1);
  std::vector<double> times(per_sample);
  for (int i = 0; i < per_sample; ++i)
    times[i] = (i % (animation.frame_count() - 1) + 0.37) * animation.frame_time();
  double checksum = 0.0;
  const auto sample_and_fk = [&] {
    for (double t : times) {
      SamplingJob{&animation, t, WrapMode::Clamp, &pose}.run();
      LocalToModelJob{&s, &pose, Transform::Identity(), model}.run();
      checksum += model.back().translation().x();
    }
  };
  const auto sample_only = [&] {
    for (double t : times) {
      SamplingJob{&animation, t, WrapMode::Clamp, &pose}.run();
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
  fmt::print("{}\n", out.dump());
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
}

}  // namespace marionette::cli
