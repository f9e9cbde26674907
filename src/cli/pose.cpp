#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/animation/clip.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skeleton/normalization.hpp"

namespace marionette::cli {
namespace {

struct PoseOptions {
  std::string spec;
  std::string clip_file;
  std::string frames;
  std::string clip;
  double fps = kKeyframedClipFps;
  bool end_sites = false;
  bool normalized = false;
};

std::vector<std::pair<std::string, double>> parse_frames(const std::string& list, int frame_count) {
  std::vector<std::pair<std::string, double>> frames;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = list.find(',', begin);
    const std::string token = list.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    double f = 0.0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), f);
    if (ec != std::errc() || end != token.data() + token.size() || !std::isfinite(f) || f < 0.0 || f > frame_count - 1)
      throw UsageError(
          fmt::format("--frames: expected frame numbers from 0 to {}, found \"{}\"", frame_count - 1, token));
    frames.emplace_back(token, f);
    if (comma == std::string::npos) return frames;
    begin = comma + 1;
  }
}

void run_pose(const PoseOptions& o) {
  const Character c = load_for_command(o.spec, o.clip_file);
  const Skeleton& s = c.skeleton;
  const std::optional<int> clip_index = select_clip(c, o.clip);
  if (!clip_index) throw UsageError(fmt::format("pose: {} has no clips", o.spec));
  const Clip& clip = c.clips[static_cast<std::size_t>(*clip_index)];
  // Channel clips have frames; keyframe clips are read as frames at --fps.
  const ChannelClip* channels = clip.channels();
  const double frame_time = channels ? channels->frame_time : 1.0 / o.fps;
  const int frame_count =
      channels ? channels->frame_count : static_cast<int>(std::floor(clip.duration() / frame_time + 1e-9)) + 1;
  if (frame_count == 0) throw UsageError(fmt::format("{}: clip \"{}\" has no frames", o.spec, clip.name()));
  const auto frames = parse_frames(o.frames, frame_count);
  const ClipPlayer player(s, clip);
  const std::vector<HierarchyItem> order = file_order(s);

  Pose pose(s.joint_count());
  std::vector<Transform> model(s.joint_count());
  std::vector<Eigen::Vector3d> tips(s.end_sites().size());
  auto pose_at = [&](double frame, const Transform& root) {
    player.sample(frame * frame_time, WrapMode::Clamp, pose);
    LocalToModelJob{&s, &pose, root, model}.run();
    end_site_positions(s, model, tips);
  };
  Transform root = Transform::Identity();
  if (o.normalized) {
    // The normalisation of frame 0, held for every frame so the motion is not distorted.
    pose_at(0.0, root);
    root = normalization_transform(skeleton_bounds(s, model));
  }

  nlohmann::ordered_json out;
  std::vector<std::string> names;
  for (const HierarchyItem& item : order) {
    if (!item.is_end_site)
      names.push_back(s.joint(item.index).name);
    else if (o.end_sites)
      names.push_back(end_site_name(s, item.index));
  }
  out["joints"] = names;
  out["frame_time"] = frame_time;
  out["frame_count"] = frame_count;
  nlohmann::ordered_json by_frame = nlohmann::ordered_json::object();
  for (const auto& [key, frame] : frames) {
    pose_at(frame, root);
    nlohmann::ordered_json positions = nlohmann::ordered_json::array();
    for (const HierarchyItem& item : order) {
      if (item.is_end_site && !o.end_sites) continue;
      const Eigen::Vector3d p = item.is_end_site ? tips[item.index] : model[item.index].translation();
      positions.push_back({p.x(), p.y(), p.z()});
    }
    by_frame[key] = std::move(positions);
  }
  out["frames"] = std::move(by_frame);
  print_json(out);
}

}  // namespace

void add_pose_command(CLI::App& app) {
  auto o = std::make_shared<PoseOptions>();
  auto* cmd = app.add_subcommand("pose", "Print world positions of every joint at some frames, as JSON");
  cmd->add_option("FILE", o->spec, "a character (see FILE above)")->required();
  cmd->add_option("--frames", o->frames, "comma-separated frame numbers; fractions interpolate (0,10,100.5)")
      ->required();
  add_clip_option(*cmd, o->clip);
  add_clip_file_option(*cmd, o->clip_file);
  cmd->add_option("--fps", o->fps, "frame rate at which keyframed clips (glTF, FBX) are read (default 30)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--end-sites", o->end_sites, "include End Sites (named <parent>_End)");
  cmd->add_flag("--normalized", o->normalized,
                "apply the object-to-world normalisation of frame 0 (power-of-ten scale, centred, feet at y=0)");
  cmd->callback([o] { run_pose(*o); });
}

}  // namespace marionette::cli
