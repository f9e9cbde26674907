// `marionette ik`: inverse kinematics from one frame of a BVH clip, written as a one-frame BVH; or, with
// --effectors-from, every frame of a clip solved so that a few joints follow it (missing markers). Either with a
// pose prior (style IK).
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/animation/clip.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/ik/effector_tracking.hpp"
#include "marionette/ik/ik_solve_job.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/joint_limits_file.hpp"
#include "marionette/io/pose_prior_file.hpp"
#include "marionette/pose_prior/learn_pose_prior.hpp"
#include "marionette/pose_prior/style_prior.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skeleton/normalization.hpp"

namespace marionette::cli {
namespace {

struct IkCommandOptions {
  std::string spec;
  int frame = 0;
  std::vector<std::string> targets;
  std::vector<std::string> pins;
  int chain = 0;
  int max_iterations = 100;
  double tolerance = -1.0;  // < 0: 1e-5 of the skeleton's height
  bool root_translation = false;
  std::string limits;
  bool no_limits = false;
  std::string prior;
  double prior_weight = 1.0;
  std::string effectors_from, frames;
  std::vector<std::string> effectors;
  std::string out;
};

int find_joint(const Skeleton& s, const std::string& name, std::string_view option) {
  const std::optional<int> j = s.find(name);
  if (!j) throw UsageError(fmt::format("{}: no joint named \"{}\" (marionette info FILE lists them)", option, name));
  return *j;
}

// "JOINT=x,y,z"; the last '=' splits, so joint names may hold '=' and ','.
IkEffector parse_target(const Skeleton& s, const std::string& text) {
  const std::size_t equals = text.rfind('=');
  if (equals == std::string::npos || equals == 0)
    throw UsageError(fmt::format("--target: expected JOINT=x,y,z, found \"{}\"", text));
  IkEffector e;
  e.joint = find_joint(s, text.substr(0, equals), "--target");
  const char* p = text.data() + equals + 1;
  const char* end = text.data() + text.size();
  for (int k = 0; k < 3; ++k) {
    double v = 0.0;
    const auto [next, ec] = std::from_chars(p, end, v);
    if (ec != std::errc() || !std::isfinite(v))
      throw UsageError(fmt::format("--target: expected JOINT=x,y,z with three finite numbers, found \"{}\"", text));
    e.target(k) = v;
    p = next;
    if (k < 2) {
      if (p == end || *p != ',')
        throw UsageError(fmt::format("--target: expected JOINT=x,y,z with three finite numbers, found \"{}\"", text));
      ++p;
    }
  }
  if (p != end) throw UsageError(fmt::format("--target: expected JOINT=x,y,z, found \"{}\"", text));
  return e;
}

// The motion row for `pose`: the start row, with the solved joints' rotation channels (in their own order) and
// the root's position channels replaced.
void write_solved_channels(const Skeleton& s, const ChannelLayout& layout, const Pose& pose,
                           std::span<const Eigen::Vector3d> degrees, std::span<const int> moved, bool root_translation,
                           std::span<double> row) {
  for (int j : moved) {
    const std::span<const Channel> channels = layout.channels(j);
    int k = 0;
    for (std::size_t c = 0; c < channels.size(); ++c)
      if (is_rotation(channels[c]))
        row[static_cast<std::size_t>(layout.offset(j)) + c] = degrees[static_cast<std::size_t>(j)](k++);
  }
  if (!root_translation) return;
  for (int r : s.roots()) {
    const std::span<const Channel> channels = layout.channels(r);
    for (std::size_t c = 0; c < channels.size(); ++c)
      if (!is_rotation(channels[c]))
        row[static_cast<std::size_t>(layout.offset(r)) + c] =
            pose.translations[static_cast<std::size_t>(r)](static_cast<int>(channel_axis(channels[c])));
  }
}

bool has_all_position_channels(std::span<const Channel> channels) {
  int found = 0;
  for (Channel c : channels)
    if (!is_rotation(c)) found |= 1 << static_cast<int>(channel_axis(c));
  return found == 7;
}

nlohmann::ordered_json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// "A:B", frames A to B inclusive, within [0, count).
std::pair<int, int> parse_frames(const std::string& text, int count) {
  int first = 0, last = count - 1;
  if (!text.empty()) {
    const std::size_t colon = text.find(':');
    const auto number = [&](std::string_view part, int& value) {
      const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
      return ec == std::errc() && end == part.data() + part.size();
    };
    if (colon == std::string::npos || !number(std::string_view(text).substr(0, colon), first) ||
        !number(std::string_view(text).substr(colon + 1), last))
      throw UsageError(fmt::format("--frames: expected A:B (frame numbers), found \"{}\"", text));
  }
  if (first < 0 || last >= count || first > last)
    throw UsageError(fmt::format("--frames: expected frames within 0:{}, found {}:{}", count - 1, first, last));
  return {first, last};
}

std::vector<std::string> split_names(const std::vector<std::string>& lists) {
  std::vector<std::string> out;
  for (const std::string& list : lists)
    for (std::size_t begin = 0; begin <= list.size();) {
      const std::size_t comma = std::min(list.find(',', begin), list.size());
      if (comma > begin) out.push_back(list.substr(begin, comma - begin));
      begin = comma + 1;
    }
  return out;
}

// Missing markers: FILE's skeleton follows CLIP's markers frame by frame; per-frame residuals and the error of
// every joint against CLIP (which holds the whole motion) are printed.
void run_tracking(const IkCommandOptions& o) {
  require_extension("--out", o.out, {".bvh", ".glb"});
  const Character c = load_for_command(o.spec);
  const Skeleton& s = c.skeleton;
  const Character source = load_for_command(o.effectors_from);
  bool same = source.skeleton.joint_count() == s.joint_count();
  for (int j = 0; same && j < s.joint_count(); ++j) same = source.skeleton.joint(j).name == s.joint(j).name;
  if (!same)
    throw UsageError(fmt::format("--effectors-from: expected a clip on the skeleton of {} ({} joints), found {} joints",
                                 o.spec, s.joint_count(), source.skeleton.joint_count()));
  if (source.clips.empty()) throw UsageError(fmt::format("--effectors-from: {} has no clip", o.effectors_from));
  const std::vector<std::string> names = split_names(o.effectors);
  if (names.empty()) throw UsageError("--effectors: expected joint names, J1,J2,...");
  std::vector<int> markers;
  for (const std::string& name : names) markers.push_back(find_joint(s, name, "--effectors"));

  const double fps = source.clips.front().channels() != nullptr ? 1.0 / source.clips.front().channels()->frame_time
                                                                : kKeyframedClipFps;
  std::vector<Pose> frames = clip_poses(source.skeleton, source.clips.front(), fps);
  const auto [first, last] = parse_frames(o.frames, static_cast<int>(frames.size()));
  frames = std::vector<Pose>(frames.begin() + first, frames.begin() + last + 1);
  const std::unique_ptr<LoadedPrior> prior = load_prior(o.prior, c);

  // The first frame starts from FILE's frame --frame (its first by default).
  Pose start = rest_pose(s);
  if (!c.clips.empty()) {
    const std::vector<Pose> own = clip_poses(s, c.clips.front(), fps);
    if (o.frame < 0 || o.frame >= static_cast<int>(own.size()))
      throw UsageError(fmt::format("--frame: expected a frame from 0 to {}, found {}", own.size() - 1, o.frame));
    start = own[static_cast<std::size_t>(o.frame)];
  }
  std::vector<Pose> solved;
  std::vector<std::vector<double>> residuals;
  EffectorTrackingJob job;
  job.skeleton = &s;
  job.layout = c.layout();
  job.reference = frames;
  job.markers = markers;
  job.start = &start;
  job.prior = prior ? prior->style.get() : nullptr;
  job.prior_weight = o.prior_weight;
  job.options.max_iterations = o.max_iterations;
  if (o.tolerance >= 0.0) job.options.tolerance = o.tolerance;
  job.output = &solved;
  job.residuals = &residuals;
  const auto started = std::chrono::steady_clock::now();
  if (!job.run()) throw UsageError("ik: the options do not make a solvable problem");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  RawPoseKeys keys;
  keys.name = "ik";
  keys.fps = fps;
  for (std::size_t f = 0; f < solved.size(); ++f)
    keys.keys.push_back(linear_key(static_cast<double>(f) / fps, solved[f]));
  keys.length = keys.keys.back().time;
  write_motion_file(o.out, c, keys, fps, TrackInterpolation::Linear);

  const HumanoidReference reference =
      find_humanoid_reference(s, c.clips.empty() ? nullptr : &c.clips.front(), std::nullopt);
  const int hips = reference.detection.map.joint(HumanoidRole::Hips);
  const std::vector<int> body = hips >= 0 ? joint_subtree(s, hips) : std::vector<int>{};
  nlohmann::ordered_json per_frame = nlohmann::ordered_json::array();
  double worst = 0.0;
  for (std::size_t f = 0; f < residuals.size(); ++f) {
    double max = 0.0;
    for (double r : residuals[f]) max = std::max(max, r);
    worst = std::max(worst, max);
    per_frame.push_back({{"frame", first + static_cast<int>(f)},
                         {"max_residual", max},
                         {"error", mean_joint_position_error(s, std::span(solved).subspan(f, 1),
                                                             std::span(frames).subspan(f, 1), body)}});
  }
  nlohmann::ordered_json out = {
      {"file", o.spec},
      {"effectors_from", o.effectors_from},
      {"effectors", names},
      {"frames", {first, last}},
      {"prior", o.prior.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(o.prior)},
      {"prior_model", prior ? nlohmann::ordered_json(prior->prior.kind()) : nlohmann::ordered_json()},
      {"prior_weight", o.prior_weight},
      {"mpjpe", mean_joint_position_error(s, solved, frames, body)},
      {"mpjpe_joints", body.empty() ? s.joint_count() : static_cast<int>(body.size())},
      {"max_residual", worst},
      {"milliseconds_per_frame", 1e3 * seconds / static_cast<double>(solved.size())},
      {"per_frame", per_frame},
      {"out", o.out}};
  print_json(out);
}

void run_ik(const IkCommandOptions& o) {
  if (!o.effectors_from.empty()) return run_tracking(o);
  if (o.targets.empty()) throw UsageError("ik: expected --target JOINT=x,y,z (or --effectors-from CLIP)");
  require_extension("--out", o.out, {".bvh"});
  const Character c = load_for_command(o.spec);
  const Skeleton& s = c.skeleton;
  if (c.layout() == nullptr || c.layout()->channel_count() == 0)
    throw UsageError(fmt::format("ik: {} has no BVH channels, and --out writes BVH", o.spec));
  const ChannelLayout& layout = *c.layout();
  const ChannelClip* clip = c.clips.empty() ? nullptr : c.clips[0].channels();
  if (!c.clips.empty() && clip == nullptr)
    throw UsageError(fmt::format("ik: the first clip of {} is keyframed; BVH output takes channel motion", o.spec));
  const int frame_count = clip != nullptr ? clip->frame_count : 0;
  if (o.frame < 0 || (frame_count > 0 && o.frame >= frame_count) || (frame_count == 0 && o.frame != 0))
    throw UsageError(
        fmt::format("--frame: expected a frame from 0 to {}, found {}", std::max(0, frame_count - 1), o.frame));

  std::vector<IkEffector> effectors;
  for (const std::string& t : o.targets) effectors.push_back(parse_target(s, t));
  std::vector<int> pins;
  for (const std::string& name : o.pins) pins.push_back(find_joint(s, name, "--pin"));
  if (o.root_translation)
    for (int r : s.roots())
      if (!has_all_position_channels(layout.channels(r)))
        throw UsageError(fmt::format("--root-translation: root \"{}\" has no X, Y and Z position channels to write",
                                     s.joint(r).name));

  // The start: that frame's row exactly, so that unsolved channels are written back as they were.
  std::vector<double> row(static_cast<std::size_t>(layout.channel_count()), 0.0);
  Pose start = rest_pose(s);
  if (clip != nullptr) {
    const std::span<const double> values = clip->frame(o.frame);
    row.assign(values.begin(), values.end());
  }
  pose_from_channels(s, layout, row, start);

  std::vector<Transform> model(static_cast<std::size_t>(s.joint_count()));
  LocalToModelJob{&s, &start, Transform::Identity(), model}.run();
  const Eigen::AlignedBox3d bounds = skeleton_bounds(s, model);
  const double height = bounds.isEmpty() ? 1.0 : std::max(bounds.sizes().maxCoeff(), 1e-12);

  JointLimits limits;
  std::string limits_file;
  if (!o.no_limits) {
    limits_file = o.limits.empty() ? joint_limits_path(o.spec).string() : o.limits;
    if (!o.limits.empty() || std::filesystem::exists(limits_file))
      limits = read_joint_limits(s, &layout, limits_file);
    else
      limits_file.clear();
  }

  Pose solved;
  std::vector<Eigen::Vector3d> degrees(static_cast<std::size_t>(s.joint_count()), Eigen::Vector3d::Zero());
  IkSolveJob job;
  job.skeleton = &s;
  job.layout = &layout;
  job.start = &start;
  job.effectors = effectors;
  job.pins = pins;
  job.chain_length = o.chain;
  job.limits = limits_file.empty() ? nullptr : &limits;
  job.output = &solved;
  job.output_degrees = degrees;
  job.options.max_iterations = o.max_iterations;
  job.options.tolerance = o.tolerance >= 0.0 ? o.tolerance : 1e-5 * height;
  job.options.solve_root_translation = o.root_translation;
  const std::unique_ptr<LoadedPrior> prior = load_prior(o.prior, c);
  job.prior = prior ? prior->style.get() : nullptr;
  job.prior_weight = o.prior_weight;
  if (!job.validate()) throw UsageError("ik: the options do not make a solvable problem");
  const IkResult result = job.run();

  write_solved_channels(s, layout, solved, degrees, result.moved_joints, o.root_translation, row);
  ChannelClip pose_clip;
  pose_clip.name = "ik";
  pose_clip.frame_time = clip != nullptr ? clip->frame_time : 1.0 / 30.0;
  pose_clip.frame_count = 1;
  pose_clip.layout = layout;
  pose_clip.values = row;
  std::vector<std::string> warnings;
  write_bvh(o.out, s, pose_clip, &warnings);
  for (const std::string& w : warnings) fmt::print(stderr, "{}: {}\n", o.out, w);

  // Residuals of the pose as written (the channels read back), not of the solver's own numbers.
  Pose written = rest_pose(s);
  pose_from_channels(s, layout, row, written);
  LocalToModelJob{&s, &written, Transform::Identity(), model}.run();
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  std::vector<std::pair<int, Eigen::Vector3d>> all;
  for (const IkEffector& e : effectors) all.emplace_back(e.joint, e.target);
  std::vector<Transform> start_model(model.size());
  LocalToModelJob{&s, &start, Transform::Identity(), start_model}.run();
  for (int pin : pins)
    if (std::none_of(effectors.begin(), effectors.end(), [pin](const IkEffector& e) { return e.joint == pin; }))
      all.emplace_back(pin, start_model[static_cast<std::size_t>(pin)].translation());
  for (std::size_t i = 0; i < all.size(); ++i) {
    const auto& [j, target] = all[i];
    const Eigen::Vector3d p = model[static_cast<std::size_t>(j)].translation();
    list.push_back({{"joint", s.joint(j).name},
                    {"pinned", i >= effectors.size()},
                    {"target", vec(target)},
                    {"position", vec(p)},
                    {"residual", (p - target).norm()}});
  }
  nlohmann::ordered_json out = {
      {"file", o.spec},
      {"frame", o.frame},
      {"iterations", result.iterations},
      {"converged", result.converged},
      {"tolerance", job.options.tolerance},
      {"degrees_of_freedom", result.degrees_of_freedom},
      {"prior", o.prior.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(o.prior)},
      {"prior_energy", result.prior_energy},
      {"limits", limits_file.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(limits_file)},
      {"effectors", list},
      {"out", o.out}};
  print_json(out);
}

}  // namespace

void add_ik_command(CLI::App& app) {
  auto o = std::make_shared<IkCommandOptions>();
  auto* cmd = app.add_subcommand("ik", "Inverse kinematics: move joints to targets from one frame, write a BVH pose");
  cmd->add_option("FILE", o->spec, "a .bvh file or builtin:")->required();
  cmd->add_option("--frame", o->frame, "the frame to start from (default 0)");
  cmd->add_option("--target", o->targets, "JOINT=x,y,z: a joint and where it should be, in file units (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--pin", o->pins, "joints that keep their position (one or more names)");
  cmd->add_option("--chain", o->chain, "ancestors of each effector the solve may turn (default 0: all)");
  cmd->add_option("--max-iterations", o->max_iterations, "at most this many iterations (default 100)")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--tolerance", o->tolerance, "stop within this distance, file units (default 1e-5 of the height)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--root-translation", o->root_translation, "let the root move as well as turn");
  auto* limits = cmd->add_option("--limits", o->limits, "joint limits JSON (default FILE.limits.json where it exists)");
  cmd->add_flag("--no-limits", o->no_limits, "ignore joint limits")->excludes(limits);
  cmd->add_option("--prior", o->prior,
                  "a pose prior (marionette prior learn): the most likely pose that meets the targets");
  cmd->add_option("--prior-weight", o->prior_weight, "the prior's weight against the targets (default 1)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--effectors-from", o->effectors_from,
                  "a clip on the same skeleton: solve each of its frames so that --effectors follow it");
  cmd->add_option("--effectors", o->effectors, "J1,J2,...: the joints that follow --effectors-from");
  cmd->add_option("--frames", o->frames, "A:B, the frames of --effectors-from to solve (default all)");
  cmd->add_option("--out", o->out, "the pose as a one-frame BVH (--effectors-from: .bvh or .glb), written atomically")
      ->required();
  cmd->callback([o] { run_ik(*o); });
}

}  // namespace marionette::cli
