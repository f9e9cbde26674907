// `marionette prior learn`: a pose prior (PCA or GPLVM) from clips on one rig, for style IK.
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/pose_prior_file.hpp"
#include "marionette/motion_matching/motion_database.hpp"
#include "marionette/pose_prior/learn_pose_prior.hpp"

namespace marionette::cli {
namespace {

struct LearnOptions {
  std::vector<std::string> inputs;
  std::string model = "gplvm", parts = "limbs", style, out;
  int latent = 3, active = PosePriorOptions{}.active, components = 0, iterations = 200;
  double fps = 30.0;
  double min_noise = PosePriorOptions{}.minimum_noise;
};

void run_learn(const LearnOptions& o) {
  require_extension("--out", o.out, {".json"});
  if (!(std::isfinite(o.fps) && o.fps > 0.0 && o.fps <= 240.0))
    throw UsageError(fmt::format("--fps: expected a rate in (0, 240], found {}", o.fps));
  const auto started = std::chrono::steady_clock::now();
  // --style keeps the files whose names carry that style (dataset-1_walk_old_001: "old").
  std::vector<std::filesystem::path> files;
  for (const std::filesystem::path& f : clip_files(o.inputs))
    if (o.style.empty() || tags_from_name(f.stem().string()).style == o.style) files.push_back(f);
  if (files.empty())
    throw InputError(fmt::format("{}: expected clips of style \"{}\", found none", fmt::join(o.inputs, ", "), o.style));
  std::vector<Character> characters;
  characters.reserve(files.size());
  std::vector<TrainingClip> clips;
  for (const std::filesystem::path& f : files) {
    characters.push_back(load_character(f.string()));
    for (const std::string& w : characters.back().warnings) fmt::print(stderr, "{}\n", w);
    for (const Clip& clip : characters.back().clips) clips.push_back({f.string(), &characters.back().skeleton, &clip});
  }
  fmt::print(stderr, "prior learn: read {} files, {} clips\n", files.size(), clips.size());
  if (clips.empty()) throw InputError(fmt::format("{}: expected clips, found none", fmt::join(o.inputs, ", ")));

  PosePriorOptions options;
  options.kind = o.model == "pca" ? PoseModelKind::Pca : PoseModelKind::Gplvm;
  options.latent = o.latent;
  options.parts = o.parts == "whole" ? GplvmParts::Whole : GplvmParts::Limbs;
  options.active = o.active;
  options.components = o.components;
  options.iterations = o.iterations;
  options.minimum_noise = o.min_noise;
  options.fps = o.fps;
  options.style = o.style;
  int reported = 0;
  PosePrior prior;
  try {
    prior = learn_pose_prior_from_clips(clips, options, [&](int step, int steps, double objective) {
      if (step > reported && (step == steps || step >= reported + 10)) {
        reported = step;
        fmt::print(stderr, "prior learn: {} step {}/{}, objective {:.6g}\n", o.model, step, steps, objective);
      }
    });
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());  // a rig that is not humanoid enough, clips on other rigs, bad sizes
  }
  write_pose_prior(o.out, prior);
  nlohmann::ordered_json summary;
  summary["out"] = o.out;
  summary["model"] = prior.kind();
  summary["style"] = prior.style;
  summary["files"] = files.size();
  summary["frames"] = prior.training_frames;
  summary["features"] = prior.layout.dimensions();
  if (const auto* m = std::get_if<GplvmPoseModel>(&prior.model)) {
    summary["parts"] = nlohmann::ordered_json::array();
    for (const GplvmPart& g : m->parts)
      summary["parts"].push_back({{"name", g.name},
                                  {"features", g.features.size()},
                                  {"latent", g.latent.cols()},
                                  {"active", g.latent.rows()},
                                  {"kernel",
                                   {{"rbf_variance", g.kernel.rbf_variance},
                                    {"inverse_width", g.kernel.inverse_width},
                                    {"bias", g.kernel.bias},
                                    {"noise_variance", g.kernel.noise_variance}}}});
  } else {
    summary["components"] = std::get<GaussianPoseModel>(prior.model).components.cols();
  }
  summary["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  print_json(summary);
}

}  // namespace

void add_prior_command(CLI::App& app) {
  auto* prior = app.add_subcommand("prior", "Pose priors learned from motion capture, for style-based IK");
  prior->require_subcommand(1);
  auto o = std::make_shared<LearnOptions>();
  auto* learn = prior->add_subcommand("learn", "A pose prior (PRIOR.json) from clips and folders of clips on one rig");
  learn->add_option("CLIPS", o->inputs, "clip files (.bvh, .glb, ...) and folders of them")->required();
  learn->add_option("--model", o->model, "pca or gplvm (default gplvm)")->check(CLI::IsMember({"pca", "gplvm"}));
  learn->add_option("--latent", o->latent, "GPLVM latent dimensions, per part (default 3)")->check(CLI::Range(1, 6));
  learn->add_option("--active", o->active, fmt::format("GPLVM active set: poses kept per part (default {})", o->active))
      ->check(CLI::Range(8, 4096));
  learn
      ->add_option("--parts", o->parts,
                   "GPLVM: limbs (one per body part: legs with the hips, torso, each arm; the default) or whole")
      ->check(CLI::IsMember({"limbs", "whole"}));
  learn->add_option("--components", o->components, "PCA components (default 0: 99% of the variance)")
      ->check(CLI::Range(0, 100000));
  learn->add_option("--iterations", o->iterations, "GPLVM L-BFGS iterations (default 200)")
      ->check(CLI::Range(0, 100000));
  learn
      ->add_option(
          "--min-noise", o->min_noise,
          fmt::format("GPLVM: the noise variance's floor, outputs at unit deviation (default {})", o->min_noise))
      ->check(CLI::Range(1e-4, 1.0));
  learn->add_option("--fps", o->fps, "the rate clips are sampled at (default 30)");
  learn->add_option("--style", o->style, "only the files of this style (from their names), and the prior's name");
  learn->add_option("--out", o->out, "the prior, .json, written atomically")->required();
  learn->callback([o] { run_learn(*o); });
}

}  // namespace marionette::cli
