// `marionette match build` (a motion-matching database from clips) and `marionette match run` (a character
// driven by a scripted stick, headless, with its quality measured).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/animation/limits.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/match_script_file.hpp"
#include "marionette/io/motion_database_file.hpp"
#include "marionette/motion_matching/matching_run.hpp"
#include "marionette/retarget/retarget_job.hpp"

namespace marionette::cli {
namespace {

struct BuildOptions {
  std::vector<std::string> inputs;
  std::string out;
  double fps = 60.0;
  bool mirror = false;
};

struct RunOptions {
  std::string database, input, character, out, search = "boxes", weights;
  bool no_foot_locking = false;
};

void run_build(const BuildOptions& o) {
  require_extension("--out", o.out, {".mmdb"});
  if (!(std::isfinite(o.fps) && o.fps > 0.0 && o.fps <= 240.0))
    throw UsageError(fmt::format("--fps: expected a rate in (0, 240], found {}", o.fps));
  const auto started = std::chrono::steady_clock::now();
  const std::vector<std::filesystem::path> files = clip_files(o.inputs);
  std::vector<Character> characters;
  characters.reserve(files.size());
  ProgressBar reading("match build: reading", files.size(), "files");
  for (std::size_t i = 0; i < files.size(); ++i) {
    characters.push_back(load_character(files[i].string()));
    for (const std::string& w : characters.back().warnings) fmt::print(stderr, "{}\n", w);
    reading.update(i + 1);
  }
  reading.finish();
  std::vector<DatabaseClip> clips;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const Character& c = characters[i];
    for (const Clip& clip : c.clips) {
      const std::string stem = files[i].stem().string();
      clips.push_back({c.clips.size() == 1 ? stem : stem + ":" + clip.name(), &c.skeleton, &clip});
    }
  }
  if (clips.empty()) throw InputError(fmt::format("{}: expected clips, found none", fmt::join(o.inputs, ", ")));
  MotionDatabase db;
  ProgressBar adding("match build: adding", clips.size(), "clips");
  try {
    db = build_motion_database(clips, {.fps = o.fps, .mirror = o.mirror},
                               [&](int done, int) { adding.update(static_cast<std::size_t>(done)); });
    adding.finish();
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());  // a clip that is not humanoid enough, or too many frames
  }
  write_motion_database(o.out, db);
  nlohmann::ordered_json summary;
  summary["out"] = o.out;
  summary["files"] = files.size();
  summary["clips"] = clips.size();
  summary["ranges"] = db.ranges.size();
  summary["frames"] = db.frame_count();
  summary["fps"] = db.fps;
  summary["joints"] = db.joint_count();
  summary["styles"] = db.styles;
  nlohmann::ordered_json gaits = nlohmann::ordered_json::object();
  for (int g = 0; g < kGaitCount; ++g) {
    int frames = 0;
    for (const MotionRange& r : db.ranges) frames += r.gait == static_cast<Gait>(g) ? r.end - r.begin : 0;
    gaits[std::string(gait_name(static_cast<Gait>(g)))] = frames;
  }
  summary["gait_frames"] = gaits;
  summary["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  print_json(summary);
}

// The script as one input per output frame, its style names resolved against the database's.
std::vector<MatchingInput> frame_inputs(const MatchScript& script, const MotionDatabase& db, const std::string& file) {
  const int frames = static_cast<int>(std::floor(script.duration * script.fps + 1e-9)) + 1;
  std::vector<int> styles;
  for (std::size_t k = 0; k < script.keys.size(); ++k) {
    const int style = db.find_style(script.keys[k].style);
    if (style < 0)
      throw InputError(fmt::format("{}: keys[{}].style: expected one of the database's styles ({}), found \"{}\"", file,
                                   k, fmt::join(db.styles, ", "), script.keys[k].style));
    styles.push_back(style);
  }
  std::vector<MatchingInput> inputs(frames);
  for (int f = 0; f < frames; ++f) {
    const MatchScriptKey& key = key_at(script, f / script.fps);
    MatchingInput& in = inputs[f];
    in.stick = key.stick;
    in.run = key.run;
    in.dash = key.dash;
    in.strafe = key.strafe;
    in.style = styles[static_cast<std::size_t>(&key - script.keys.data())];
  }
  return inputs;  // strafing holds the facing it began with: the headless run has no camera
}

void run_match(const RunOptions& o) {
  require_extension("--out", o.out, {".bvh", ".glb"});
  if (o.search != "boxes" && o.search != "brute")
    throw UsageError(fmt::format("--search: expected boxes or brute, found \"{}\"", o.search));
  MatchingOptions options;
  options.weights = weights_option(o.weights);
  const MotionDatabase db = read_motion_database(o.database);
  const MatchScript script = read_match_script(o.input);
  const std::vector<MatchingInput> inputs = frame_inputs(script, db, o.input);
  std::optional<Character> target;
  if (!o.character.empty()) target = load_for_command(o.character);
  const int joints = std::max(db.joint_count(), target ? target->skeleton.joint_count() : 0);
  if (static_cast<double>(inputs.size()) * joints > kMaxBakedJointSamples)
    throw InputError(fmt::format("{}: expected at most {} frames times joints, found {} frames of {} joints", o.input,
                                 kMaxBakedJointSamples, inputs.size(), joints));

  options.search = o.search == "brute" ? SearchMethod::BruteForce : SearchMethod::Boxes;
  options.foot_locking = !o.no_foot_locking;
  const MatchingDatabase matching = prepare_matching_database(db, options.weights);
  const MatchingRun run = run_matching(matching, options, inputs, script.fps);

  Character written;
  RawPoseKeys keys;
  keys.fps = script.fps;
  if (target) {
    // The database's skeleton's motion onto the character, frame by frame.
    const HumanoidReference reference = find_humanoid_reference(
        target->skeleton, target->clips.empty() ? nullptr : &target->clips.front(), std::nullopt);
    if (!reference.detection.map.missing_core_roles().empty())
      throw InputError(
          fmt::format("{}: expected a humanoid character, found one without a full humanoid map", target->source));
    const Pose db_reference = database_reference_pose(db);
    const RetargetRig rig =
        build_retarget_rig({&db.skeleton, &db.map, &db_reference, nullptr},
                           {&target->skeleton, &reference.detection.map, &reference.pose, target->layout()});
    RetargetWorkspace workspace;
    Pose pose(target->skeleton.joint_count());
    for (std::size_t f = 0; f < run.poses.size(); ++f) {
      RetargetJob{&rig, &run.poses[f], {}, &workspace, &pose}.run();
      keys.keys.push_back(linear_key(static_cast<double>(f) / script.fps, pose));
    }
    written = std::move(*target);
  } else {
    written.source = o.database;
    written.skeleton = db.skeleton;
    for (std::size_t f = 0; f < run.poses.size(); ++f)
      keys.keys.push_back(linear_key(static_cast<double>(f) / script.fps, run.poses[f]));
  }
  keys.length = keys.keys.empty() ? 0.0 : keys.keys.back().time;
  write_motion_file(o.out, written, keys, script.fps, TrackInterpolation::Linear);

  const MatchingReport& r = run.report;
  nlohmann::ordered_json summary;
  summary["out"] = o.out;
  summary["frames"] = r.frames;
  summary["fps"] = script.fps;
  summary["weights"] = format_feature_weights(options.weights);
  summary["searches"] = r.searches;
  summary["transitions"] = r.transitions;
  summary["search_us"] = {{"median", r.search_median_microseconds}, {"p99", r.search_p99_microseconds}};
  summary["foot_sliding_cm_s"] = {{"locked", r.foot_sliding_cm_per_s}, {"unlocked", r.foot_sliding_unlocked_cm_per_s}};
  summary["heading_error_deg"] = {{"median", r.heading_error_median_degrees}, {"each", r.heading_errors_degrees}};
  nlohmann::ordered_json speeds = nlohmann::ordered_json::array();
  for (const MatchingReport::GaitSpeed& s : r.speeds)
    speeds.push_back({{"gait", gait_name(s.gait)},
                      {"reached", s.reached},
                      {"expected", s.expected},
                      {"ratio", s.expected > 0.0 ? s.reached / s.expected : 0.0}});
  summary["speeds"] = speeds;
  summary["stop_s"] = r.stop_seconds;
  summary["joint_change_deg"] = {
      {"largest", r.largest_joint_change_degrees}, {"database_p999", r.database_p999_degrees}, {"pops", r.pops}};
  print_json(summary);
}

}  // namespace

FeatureWeights weights_option(const std::string& text) {
  if (text.empty()) return {};
  try {
    return parse_feature_weights(text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("--weights: {}", e.what()));
  }
}

void add_match_command(CLI::App& app) {
  auto* match = app.add_subcommand("match", "Motion matching: build a database of clips, drive a character from it");
  match->require_subcommand(1);

  auto b = std::make_shared<BuildOptions>();
  auto* build = match->add_subcommand("build", "A motion-matching database (.mmdb) from clips and folders of clips");
  build->add_option("CLIPS", b->inputs, "clip files (.bvh, .glb, ...) and folders of them; tags from the file names")
      ->required();
  build->add_flag("--mirror", b->mirror, "add each clip's mirror image (left and right swapped)");
  build->add_option("--fps", b->fps, "the database's frame rate (default 60)");
  build->add_option("--out", b->out, "the database, written atomically (.mmdb)")->required();
  build->callback([b] { run_build(*b); });

  auto r = std::make_shared<RunOptions>();
  auto* run = match->add_subcommand("run", "Drive the database's character by a scripted stick; print its quality");
  run->add_option("DB", r->database, "a database from `match build`")->required();
  run->add_option("--input", r->input,
                  "the script: {\"fps\": 60, \"duration\": S, \"keys\": [{\"t\": 0, \"stick\": [x, z], \"run\": false, "
                  "\"strafe\": false, \"style\": \"normal\"}, ...]}")
      ->required();
  run->add_option("--character", r->character, "show the motion on this humanoid character (retargeted)");
  run->add_option("--search", r->search, "boxes (default) or brute: the same frames, at another speed");
  run->add_option("--weights", r->weights, kWeightsHelp);
  run->add_flag("--no-foot-locking", r->no_foot_locking, "let the feet slide as the database's frames do");
  run->add_option("--out", r->out, "output, written atomically: .bvh or .glb (with the character's skin)")->required();
  run->callback([r] { run_match(*r); });
}

}  // namespace marionette::cli
