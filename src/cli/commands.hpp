#pragma once
// The subcommands of `marionette`. Each registers itself on the app; main maps errors to the exit codes of
// marionette/io/errors.hpp.
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json_fwd.hpp>

#include "marionette/animation/keys.hpp"
#include "marionette/animation/raw_track_clip.hpp"
#include "marionette/pose_prior/pose_prior.hpp"
#include "marionette/pose_prior/style_prior.hpp"
#include "marionette/project/document.hpp"

namespace marionette {
struct FeatureWeights;  // motion_matching/motion_database.hpp
}  // namespace marionette

namespace marionette::cli {

// Bad usage: options or values that do not make a command (exit code 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void add_info_command(CLI::App& app);
void add_pose_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_skin_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_bench_render_command(CLI::App& app);  // `bench render`, after add_bench_command
void add_bake_command(CLI::App& app);
void add_ik_command(CLI::App& app);
void add_retarget_command(CLI::App& app);
void add_match_command(CLI::App& app);
void add_prior_command(CLI::App& app);
void add_capture_command(CLI::App& app);
void add_bench_capture_command(CLI::App& app);  // `bench capture`, after add_bench_command
// The --weights option of `match run` and `bench match`: parse_feature_weights of `text` (the defaults where
// empty), UsageError otherwise.
FeatureWeights weights_option(const std::string& text);
inline constexpr const char* kWeightsHelp =
    "feature weights as group=value,... (foot_position, foot_velocity, hips_velocity, trajectory_position, "
    "trajectory_direction; default 0.75, 1, 1, 1, 1.5)";

// The window on the built-in character: `marionette` with no subcommand.
void run_default_view();
// "WxH" as width and height (UsageError otherwise).
std::pair<int, int> parse_size(const std::string& text);

// open_document's character, with its warnings on stderr. With a clip file, that file's clips replace the character's
// (load_clip_onto: by joint name on the same rig, else through the humanoid maps), so --clip counts them.
Character load_for_command(std::string_view spec, const std::string& clip_file = {});
// The --clip-file option of the commands that play clips.
void add_clip_file_option(CLI::App& command, std::string& clip_file);
// The --clip option: a clip index or name, for select_clip.
void add_clip_option(CLI::App& command, std::string& clip);
// The index of the clip --clip names, an index from 0 or a clip name; clip 0 when `choice` is empty, none
// when the character has no clips. UsageError otherwise:
// --clip: expected a clip index 0..N-1 or a clip name ("walk", "run"), found "x".
std::optional<int> select_clip(const Character& c, const std::string& choice);

// Keyframed clips (glTF, FBX) have no frames of their own; --frame reads them at this rate.
inline constexpr double kKeyframedClipFps = 30.0;

// UsageError unless `path` ends in one of `extensions` (".bvh", ".glb"), naming the option as `what`:
// --out: expected a file ending in .bvh or .glb, found "x.txt".
void require_extension(std::string_view what, const std::string& path,
                       std::initializer_list<std::string_view> extensions);

// Keys on `character` sampled every 1/fps seconds into `out`, written atomically: .bvh (the character's skeleton,
// each joint in its own channel order where it has one; the writer's warnings on stderr as "OUT: warning"), else
// .glb (the character, its skin and one clip of `interpolation` tracks). Returns the number of frames written.
int write_motion_file(const std::filesystem::path& out, const Character& character, const RawPoseKeys& keys, double fps,
                      TrackInterpolation interpolation);

// The character files of CLIPS_OR_FOLDERS inputs: files as given, folders' files (not their subfolders') by name.
// InputError for a folder without any.
std::vector<std::filesystem::path> clip_files(const std::vector<std::string>& inputs);

// A key of linear interpolation, for motion written frame by frame.
PoseKey linear_key(double time, const Pose& pose);

// The whole of `text` as a decimal int, or none.
std::optional<int> parse_int(std::string_view text);

// Where a file name pattern numbers a sequence (render --frames, capture --overlay): the first "%d" or "%0Nd"
// in it; begin is npos where there is none.
struct NumberField {
  std::size_t begin = std::string::npos, end = 0;
  int width = 0;
};
NumberField number_field(const std::string& pattern);
// The pattern with its number field replaced by `index`.
std::string sequence_path(const std::string& pattern, int index);

// Progress of long work on stderr: "capture: [=========>          ] 120/300 frames, 24.8/s, 7 s left", redrawn in
// place on a terminal; elsewhere (a log, a pipe) a line at every tenth of the work. A total of 0 (unknown) shows
// the count and the rate (elsewhere every 100). finish() ends the line.
class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total, std::string unit);
  void update(std::size_t done);
  void finish();

 private:
  std::string label_, unit_;
  std::size_t total_;
  bool terminal_;
  int last_tenth_ = -1;
  double started_, last_drawn_ = -1;
};

// A prior from PRIOR.json bound to the character (make_style_prior), with the prior it owns; none for an
// empty path. InputError for a file that does not read or does not bind to the character.
struct LoadedPrior {
  PosePrior prior;
  std::unique_ptr<StylePrior> style;
};
std::unique_ptr<LoadedPrior> load_prior(const std::string& path, const Character& c);

// The median of timing samples (the upper one of an even count; 0 for none).
double median(std::vector<double> samples);

// A command's result on stdout, as JSON on one line (indent < 0) or indented. Bytes that are not UTF-8 (file
// and joint names may hold any) become U+FFFD rather than an exception.
void print_json(const nlohmann::ordered_json& result, int indent = -1);

}  // namespace marionette::cli
