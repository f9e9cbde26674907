// `marionette view [FILE]` (and `marionette` alone): the interactive window.
#include <map>
#include <memory>
#include <string>

#include "app/app.hpp"
#include "commands.hpp"

namespace marionette::cli {
namespace {

const std::map<std::string, View> kViewNames = {{"skeleton", View::Skeleton},
                                                {"cpu-lbs", View::CpuLinear},
                                                {"gpu-lbs", View::GpuLinear},
                                                {"cpu-dqs", View::CpuDualQuaternion},
                                                {"gpu-dqs", View::GpuDualQuaternion}};

struct ViewOptions {
  std::string file = "builtin:";
  std::string size = "1280x800";
  std::string view = "skeleton";
  double quit_after = 0.0;
  std::string match;
  std::vector<std::string> priors;
  bool play = false;
  std::string clip_file;
  std::string video;
  bool capture = false;
};

void run_view(const ViewOptions& o) {
  const auto [width, height] = parse_size(o.size);
  try {
    if (o.play && o.match.empty()) throw UsageError("--play needs a motion database: --match DB.mmdb");
    app::run_app({o.file, width, height, kViewNames.at(o.view), o.quit_after, o.match, o.play, o.clip_file, o.priors,
                  o.video, o.capture});
  } catch (const app::WindowError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  auto* cmd = app.add_subcommand("view", "Open the window on FILE (default builtin:); `marionette` alone does too");
  cmd->add_option("FILE", o->file, "any supported file, or builtin:");
  cmd->add_option("--size", o->size, "window size WxH (default 1280x800)");
  cmd->add_option("--view", o->view, "the view to start in: skeleton, cpu-lbs, gpu-lbs, cpu-dqs, gpu-dqs")
      ->check(CLI::IsMember(kViewNames));
  cmd->add_option("--quit-after", o->quit_after,
                  "run S seconds with vsync off, then quit and print {frames, seconds, fps} as JSON");
  cmd->add_option("--match", o->match,
                  "a motion database (.mmdb, from `marionette match build`) for play mode (key 6)");
  cmd->add_flag("--play", o->play, "start in play mode (with --match)");
  cmd->add_option("--clip-file", o->clip_file,
                  "play this file's clip on FILE through the humanoid maps, live (the Retarget panel)");
  cmd->add_option("--video", o->video,
                  "a video, image or folder of images for the Capture panel, shown beside the character");
  cmd->add_flag("--capture", o->capture, "capture --video onto the timeline at once");
  cmd->add_option("--prior", o->priors, "pose priors (PRIOR.json) for style IK: right-drag joints in a style");
  cmd->callback([o] { run_view(*o); });
}

void run_default_view() { run_view({}); }

}  // namespace marionette::cli
