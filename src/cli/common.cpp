// What the subcommands share: loading, the --clip and --clip-file options, output names, motion files, medians,
// JSON.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <utility>

#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/animation/bake.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/gltf/gltf_writer.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/pose_prior_file.hpp"
#include "marionette/project/clip_file.hpp"

namespace marionette::cli {

Character load_for_command(std::string_view spec, const std::string& clip_file) {
  Character c = open_document(spec).character;
  if (!clip_file.empty()) {
    // The character's own clips are dropped once the file's are on: its first may give its reference pose (Bandai).
    const auto own = static_cast<std::ptrdiff_t>(c.clips.size());
    load_clip_onto(c, clip_file);
    c.clips.erase(c.clips.begin(), c.clips.begin() + own);
  }
  for (const std::string& w : c.warnings) fmt::print(stderr, "{}\n", w);
  return c;
}

void add_clip_file_option(CLI::App& command, std::string& clip_file) {
  command.add_option(
      "--clip-file", clip_file,
      "play the clips of this file instead: by joint name on the same rig (walk.fbx on arnaud.fbx), else "
      "retargeted through the humanoid maps (a Bandai walk on builtin:)");
}

void add_clip_option(CLI::App& command, std::string& clip) {
  command.add_option("--clip", clip, "clip index from 0, or clip name (default 0)");
}

std::optional<int> select_clip(const Character& c, const std::string& choice) {
  if (c.clips.empty()) {
    if (choice.empty()) return std::nullopt;
    throw UsageError(fmt::format("--clip: {} has no clips, found \"{}\"", c.source, choice));
  }
  if (choice.empty()) return 0;
  std::size_t index = 0;
  const auto [end, ec] = std::from_chars(choice.data(), choice.data() + choice.size(), index);
  if (ec == std::errc() && end == choice.data() + choice.size() && index < c.clips.size())
    return static_cast<int>(index);
  const auto named = std::ranges::find(c.clips, choice, &Clip::name);
  if (named != c.clips.end()) return static_cast<int>(named - c.clips.begin());
  std::vector<std::string> names;
  for (const Clip& clip : c.clips) names.push_back(fmt::format("\"{}\"", clip.name()));
  throw UsageError(fmt::format("--clip: expected a clip index 0..{} or a clip name ({}), found \"{}\"",
                               c.clips.size() - 1, fmt::join(names, ", "), choice));
}

void require_extension(std::string_view what, const std::string& path,
                       std::initializer_list<std::string_view> extensions) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (std::ranges::find(extensions, ext) != extensions.end()) return;
  std::vector<std::string_view> listed(extensions);
  const std::string last(listed.back());
  listed.pop_back();
  const std::string choices = listed.empty() ? last : fmt::format("{} or {}", fmt::join(listed, ", "), last);
  throw UsageError(fmt::format("{}: expected a file ending in {}, found \"{}\"", what, choices, path));
}

int write_motion_file(const std::filesystem::path& out, const Character& character, const RawPoseKeys& keys, double fps,
                      TrackInterpolation interpolation) {
  if (out.extension() == ".bvh") {
    const Skeleton skeleton = bvh_export_skeleton(character.skeleton);
    const ChannelLayout layout = bvh_export_layout(character.skeleton, character.layout(), keys);
    const ChannelClip motion = keys_to_channel_clip(character.skeleton, keys, layout, fps);
    std::vector<std::string> warnings;
    write_bvh(out, skeleton, motion, &warnings);
    for (const std::string& w : warnings) fmt::print(stderr, "{}: {}\n", out.string(), w);
    return motion.frame_count;
  }
  const Clip clip{keys_to_track_clip(character.skeleton, keys, fps, interpolation)};
  write_glb(out, character.skeleton, character.meshes, std::span<const Clip>(&clip, 1));
  return clip.tracks()->joints.empty() ? 0 : static_cast<int>(clip.tracks()->joints[0].rotation.times.size());
}

std::optional<int> parse_int(std::string_view text) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

NumberField number_field(const std::string& pattern) {
  for (std::size_t p = pattern.find('%'); p != std::string::npos; p = pattern.find('%', p + 1)) {
    std::size_t q = p + 1;
    while (q < pattern.size() && pattern[q] >= '0' && pattern[q] <= '9') ++q;
    if (q < pattern.size() && pattern[q] == 'd')
      return {p, q + 1, q > p + 1 ? parse_int(std::string_view(pattern).substr(p + 1, q - p - 1)).value_or(0) : 0};
  }
  return {};
}

std::string sequence_path(const std::string& pattern, int index) {
  const NumberField f = number_field(pattern);
  return pattern.substr(0, f.begin) + fmt::format("{:0{}}", index, f.width) + pattern.substr(f.end);
}

namespace {
constexpr std::size_t kMaxFolderClips = 100'000;  // a folder of clips to read, at most

double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ProgressBar::ProgressBar(std::string label, std::size_t total, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      terminal_(isatty(fileno(stderr)) == 1),
      started_(seconds_now()) {}

void ProgressBar::update(std::size_t done) {
  const double now = seconds_now(), elapsed = now - started_;
  const double fraction = total_ > 0 ? std::min(1.0, static_cast<double>(done) / static_cast<double>(total_)) : 1.0;
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  if (total_ == 0) {  // a video whose container does not say how long it is: the count and the rate alone
    if (terminal_ ? now - last_drawn_ < 0.1 : done % 100 != 0) return;
    last_drawn_ = now;
    const std::string line = fmt::format("{}: {} {}, {:.1f}/s", label_, done, unit_, rate);
    if (terminal_)
      fmt::print(stderr, "\r{}\x1b[K", line);
    else
      fmt::print(stderr, "{}\n", line);
    return;
  }
  if (terminal_) {
    if (now - last_drawn_ < 0.1 && done < total_) return;  // redrawing faster than the eye is wasted output
    last_drawn_ = now;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    const std::string bar = std::string(static_cast<std::size_t>(filled), '=') + (filled < kWidth ? ">" : "") +
                            std::string(static_cast<std::size_t>(std::max(0, kWidth - filled - 1)), ' ');
    const double left = rate > 0 ? static_cast<double>(total_ - std::min(done, total_)) / rate : 0.0;
    fmt::print(stderr, "\r{}: [{}] {}/{} {}, {:.1f}/s, {:.0f} s left\x1b[K", label_, bar, done, total_, unit_, rate,
               left);
    return;
  }
  const int tenth = static_cast<int>(fraction * 10);
  if (tenth == last_tenth_) return;
  last_tenth_ = tenth;
  fmt::print(stderr, "{}: {}/{} {} ({:.0f}%), {:.1f}/s\n", label_, done, total_, unit_, 100 * fraction, rate);
}

void ProgressBar::finish() {
  if (terminal_) fmt::print(stderr, "\n");
}

std::unique_ptr<LoadedPrior> load_prior(const std::string& path, const Character& c) {
  if (path.empty()) return nullptr;
  auto loaded = std::make_unique<LoadedPrior>();
  loaded->prior = read_pose_prior(path);
  const WeightedPosePrior parts[] = {{&loaded->prior, 1.0}};
  try {
    loaded->style = make_style_prior(c.skeleton, c.clips.empty() ? nullptr : &c.clips.front(), parts);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
  return loaded;
}

double median(std::vector<double> samples) {
  if (samples.empty()) return 0.0;
  const auto middle = samples.begin() + static_cast<std::ptrdiff_t>(samples.size() / 2);
  std::nth_element(samples.begin(), middle, samples.end());
  return *middle;
}

void print_json(const nlohmann::ordered_json& result, int indent) {
  fmt::print("{}\n", result.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace));
}

std::vector<std::filesystem::path> clip_files(const std::vector<std::string>& inputs) {
  std::vector<std::filesystem::path> files;
  for (const std::string& input : inputs) {
    std::error_code error;
    if (std::filesystem::is_directory(input, error)) {
      const std::vector<std::filesystem::path> found = list_folder(
          input, [](const std::filesystem::path& file) { return is_character_spec(file.string()); }, kMaxFolderClips,
          "clip files", "a folder with clip files (.bvh, .glb, ...)");
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.emplace_back(input);
    }
  }
  return files;
}

PoseKey linear_key(double time, const Pose& pose) {
  PoseKey key;
  key.time = time;
  key.pose = pose;
  key.interpolation = KeyInterpolation::Linear;
  return key;
}

}  // namespace marionette::cli
