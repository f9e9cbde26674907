// `marionette capture INPUT --out OUT.bvh|OUT.glb`: a video, an image or a folder of images (or another
// estimator's keypoints) to a clip on a humanoid character: MediaPipe Pose's landmarks per frame
// (pose_estimation/), fitted onto the character (capture/landmark_fit), optionally drawn over the frames.
// `marionette bench capture INPUT`: the same path timed stage by stage.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/capture/landmark_fit.hpp"
#include "marionette/capture/pose_error.hpp"
#include "marionette/io/humanoid_map_file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/keypoints_file.hpp"
#include "marionette/media/drawing.hpp"
#include "marionette/media/frame_source.hpp"
#include "marionette/media/image_file.hpp"
#include "marionette/pose_estimation/pose_estimator.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette::cli {
namespace {

struct CaptureOptions {
  std::string input, keypoints, format, model = "full", to = "builtin:", map, out, landmarks, overlay, prior;
  std::string truth, models_dir;
  double prior_weight = 1.0, fov = kDefaultVerticalFovDegrees, fps = 30.0;
  std::string size;  // for keypoints without an input: WxH
  int threads = 0;   // PoseEstimatorOptions's choice
  bool no_filter = false, no_foot_lock = false, image_only = false, no_resolve = false;
  double person_lengths = 0;  // > 0: the rig's units per metre, for a rig with the person's limb lengths
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

FrameSourceOptions frame_options(const CaptureOptions& o) {
  FrameSourceOptions f;
  f.image_fps = o.fps;
  return f;
}

PoseModel model_option(const std::string& name) {
  const std::optional<PoseModel> m = parse_pose_model(name);
  if (!m) throw UsageError(fmt::format("--model: expected lite, full or heavy, found \"{}\"", name));
  return *m;
}

PoseEstimatorOptions estimator_options(const CaptureOptions& o) {
  PoseEstimatorOptions e;
  e.model = model_option(o.model);
  e.threads = o.threads;
  if (!o.models_dir.empty()) e.models_dir = o.models_dir;
  return e;
}

// MediaPipe's landmarks of every frame of the input, with a progress bar.
LandmarkPass estimate_landmarks(const CaptureOptions& o) {
  PoseEstimator estimator = PoseEstimator::load(estimator_options(o));
  const std::unique_ptr<FrameSource> source = open_frame_source(o.input, frame_options(o));
  ProgressBar progress("capture", static_cast<std::size_t>(source->info().frame_count.value_or(0)), "frames");
  LandmarkPass pass = estimate_frames(estimator, *source, o.fps, kMaxKeypointFrames, [&](std::size_t done) {
    progress.update(done);
    return true;
  });
  progress.finish();
  return pass;
}

// TARGET's rig for fitting, through its humanoid map; InputError for one without arms and legs.
LandmarkFitRig fit_rig(const Skeleton& skeleton, const Character& target, const HumanoidMap& map,
                       const Pose& reference) {
  try {
    return build_landmark_fit_rig(skeleton, target.layout(), map, reference);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", target.source, e.what()));
  }
}

LandmarkSequence read_keypoint_landmarks(const CaptureOptions& o) {
  KeypointsOptions k;
  if (!o.format.empty()) {
    k.format = parse_keypoints_format(o.format);
    if (!k.format)
      throw UsageError(fmt::format("--format: expected coco, openpose or mediapipe, found \"{}\"", o.format));
  }
  k.fps = o.fps;
  if (!o.input.empty()) {
    const FrameSourceInfo info = open_frame_source(o.input, frame_options(o))->info();
    k.width = info.width;
    k.height = info.height;
    if (info.fps > 0) k.fps = info.fps;
  } else if (!o.size.empty()) {
    std::tie(k.width, k.height) = parse_size(o.size);
  }
  LandmarkSequence sequence = read_keypoints(o.keypoints, k);
  if (sequence.width <= 0 || sequence.height <= 0)
    throw UsageError(
        fmt::format("{}: the keypoints do not give the image's size: give INPUT (the video they came "
                    "from) or --size WxH",
                    o.keypoints));
  return sequence;
}

// The clip's frames as ranges [first, last] of frames without a person.
nlohmann::ordered_json missing_ranges(const LandmarkFitResult& fit) {
  nlohmann::ordered_json ranges = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < fit.frames.size(); ++i) {
    if (fit.frames[i].found) continue;
    std::size_t j = i;
    while (j + 1 < fit.frames.size() && !fit.frames[j + 1].found) ++j;
    ranges.push_back({i, j});
    i = j;
  }
  return ranges;
}

// Where the fitted skeleton's joints fall in the image: model space back to the camera, then projected.
std::vector<Eigen::Vector2f> project_joints(const Skeleton& skeleton, const Pose& pose, const LandmarkFitResult& fit,
                                            const PinholeCamera& camera) {
  std::vector<Transform> model(static_cast<std::size_t>(skeleton.joint_count()));
  LocalToModelJob{.skeleton = &skeleton, .pose = &pose, .root = Transform::Identity(), .output = model}.run();
  const Transform camera_from_model = fit.model_from_camera.inverse();
  std::vector<Eigen::Vector2f> points;
  points.reserve(model.size());
  for (const Transform& t : model) {
    const Eigen::Vector3d c = camera_from_model * t.translation();
    points.push_back(c.z() > 1e-6 ? Eigen::Vector2f(camera.project(c).cast<float>())
                                  : Eigen::Vector2f::Constant(std::numeric_limits<float>::quiet_NaN()));
  }
  return points;
}

// Each input frame with its landmarks and the fitted skeleton drawn over it, numbered by frame.
void write_overlays(const CaptureOptions& o, const Skeleton& skeleton, const LandmarkSequence& landmarks,
                    const LandmarkFitResult& fit) {
  const std::unique_ptr<FrameSource> source = open_frame_source(o.input, frame_options(o));
  const PinholeCamera camera{landmarks.width, landmarks.height, o.fov};
  ProgressBar progress("capture: overlay", landmarks.frames.size(), "frames");
  VideoFrame frame;
  for (std::size_t i = 0; i < landmarks.frames.size() && source->next(frame); ++i) {
    if (fit.poses[i]) {
      const std::vector<Eigen::Vector2f> points = project_joints(skeleton, *fit.poses[i], fit, camera);
      draw_bones(frame.image, points, skeleton.parents(), Rgb{255, 255, 255}, 3.0f, 4.0f);
    }
    if (landmarks.frames[i]) draw_landmarks(frame.image, *landmarks.frames[i]);
    write_png(sequence_path(o.overlay, static_cast<int>(i)), frame.image);
    progress.update(i + 1);
  }
  progress.finish();
}

// --truth: the fitted limb joints against a clip of the true motion on the target, frame by frame at the
// input's rate: the mean PA-MPJPE (each frame aligned by a similarity transform first, as pose estimation
// reports it) in the target's units.
nlohmann::ordered_json truth_error(const CaptureOptions& o, const LandmarkFitRig& rig, const Pose& reference,
                                   const LandmarkFitResult& fit, double fps) {
  const Character truth = load_for_command(o.to, o.truth);
  if (truth.clips.empty()) throw InputError(fmt::format("{}: expected a clip, found none", o.truth));
  const ClipPlayer player(truth.skeleton, truth.clips.front());
  // The truth on the target as loaded (the fit's rig may be sized to the person).
  const LandmarkFitRig truth_rig = build_landmark_fit_rig(truth.skeleton, truth.layout(), rig.map, reference);
  Pose pose(truth.skeleton.joint_count());
  std::vector<double> errors;
  for (std::size_t i = 0; i < fit.poses.size(); ++i) {
    if (!fit.poses[i] || !player.sample(static_cast<double>(i) / fps, WrapMode::Clamp, pose)) continue;
    errors.push_back(
        procrustes_aligned_mpjpe(limb_joint_positions(rig, *fit.poses[i]), limb_joint_positions(truth_rig, pose)));
  }
  double sum = 0;
  for (double e : errors) sum += e;
  return {{"clip", o.truth},
          {"frames", errors.size()},
          {"pa_mpjpe", errors.empty() ? 0.0 : sum / static_cast<double>(errors.size())},
          {"pa_mpjpe_median", median(errors)}};
}

void run_capture(const CaptureOptions& o) {
  require_extension("--out", o.out, {".bvh", ".glb"});
  if (!o.landmarks.empty()) require_extension("--landmarks", o.landmarks, {".json"});
  if (o.input.empty() && o.keypoints.empty()) throw UsageError("capture: expected INPUT, or --keypoints FILE");
  if (!o.overlay.empty()) {
    if (o.input.empty()) throw UsageError("--overlay: draws on INPUT's frames: give INPUT");
    if (number_field(o.overlay).begin == std::string::npos)
      throw UsageError(
          fmt::format("--overlay: expected a %04d in the name for the frame number, found \"{}\"", o.overlay));
  }
  if (!(o.fps > 0 && o.fps <= 1000))
    throw UsageError(fmt::format("--fps: expected a rate in (0, 1000], found {}", o.fps));
  if (!(o.fov > 1 && o.fov < 179))
    throw UsageError(fmt::format("--fov: expected degrees in (1, 179), found {}", o.fov));
  if (o.keypoints.empty()) model_option(o.model);  // a bad --model is a usage error before any work

  Character target = load_for_command(o.to);
  const MappedHumanoid mapped = map_humanoid(target.skeleton, target.clips.empty() ? nullptr : &target.clips.front(),
                                             std::nullopt, o.map, target.source);
  const std::unique_ptr<LoadedPrior> prior = load_prior(o.prior, target);

  const auto started = std::chrono::steady_clock::now();
  LandmarkPass pass;
  if (o.keypoints.empty())
    pass = estimate_landmarks(o);
  else
    pass.landmarks = read_keypoint_landmarks(o);
  const LandmarkSequence& landmarks = pass.landmarks;
  if (!o.landmarks.empty()) write_landmarks(o.landmarks, landmarks);

  LandmarkFitRig rig = fit_rig(target.skeleton, target, mapped.map, mapped.reference.pose);
  if (o.person_lengths > 0) {
    // A new rig for the person: the target's with the clip's median limb lengths. Its skin, bound to the old
    // lengths, is left out.
    SizedRig sized;
    try {
      sized = size_rig_to_landmarks(rig, landmarks, o.person_lengths);
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("{}: {}", o.keypoints.empty() ? o.input : o.keypoints, e.what()));
    }
    target.skeleton = std::move(sized.skeleton);
    target.meshes.clear();
    rig = fit_rig(target.skeleton, target, mapped.map, sized.reference);
  }
  LandmarkFitResult fit;
  LandmarkFitJob job{.rig = &rig, .landmarks = &landmarks, .options = {}, .output = &fit};
  job.options.input = o.image_only ? LandmarkInput::Image : LandmarkInput::Automatic;
  job.options.filter = !o.no_filter;
  job.options.vertical_fov_degrees = o.fov;
  job.options.prior = prior ? prior->style.get() : nullptr;
  job.options.prior_weight = o.prior_weight;
  job.options.lock_feet = !o.no_foot_lock;
  job.options.resolve_facing = job.options.resolve_depth = !o.no_resolve;
  const auto fit_started = std::chrono::steady_clock::now();
  if (!job.run())
    throw InputError(fmt::format("{}: the landmarks cannot be fitted (sizes, times or values out of range)",
                                 o.keypoints.empty() ? o.input : o.keypoints));
  const double fit_seconds = seconds_since(fit_started);
  const std::size_t found = fit.keys.keys.size();  // a key per frame fitted
  if (found == 0)
    throw InputError(fmt::format("{}: expected a person in some frame, found none in {} frames",
                                 o.keypoints.empty() ? o.input : o.keypoints, landmarks.frames.size()));
  const int written = write_motion_file(o.out, target, fit.keys, landmarks.fps, TrackInterpolation::Linear);
  if (!o.overlay.empty()) write_overlays(o, target.skeleton, landmarks, fit);

  nlohmann::ordered_json summary;
  summary["out"] = o.out;
  summary["input"] = o.keypoints.empty() ? o.input : o.keypoints;
  summary["model"] = landmarks.model;
  summary["size"] = {landmarks.width, landmarks.height};
  summary["fps"] = landmarks.fps;
  summary["frames"] = landmarks.frames.size();
  summary["frames_with_person"] = found;
  summary["frames_written"] = written;
  summary["missing"] = missing_ranges(fit);
  double residual = 0, reprojection = 0;
  int contacts = 0;
  for (const LandmarkFitFrameInfo& f : fit.frames) {
    if (!f.found) continue;
    residual += f.residual;
    reprojection += f.reprojection_error;
    contacts += f.contacts[0] + f.contacts[1];
  }
  summary["mean_residual"] = residual / static_cast<double>(found);
  summary["mean_reprojection_px"] = reprojection / static_cast<double>(found);
  summary["foot_contact_frames"] = contacts;
  const double n = static_cast<double>(std::max<std::size_t>(landmarks.frames.size(), 1));
  const auto total = [](const std::vector<double>& ms) { return std::accumulate(ms.begin(), ms.end(), 0.0); };
  summary["ms_per_frame"] = {
      {"decode", total(pass.decode_ms) / n}, {"estimate", total(pass.estimate_ms) / n}, {"fit", 1e3 * fit_seconds / n}};
  summary["seconds"] = seconds_since(started);
  if (!o.landmarks.empty()) summary["landmarks"] = o.landmarks;
  if (!o.truth.empty()) summary["truth"] = truth_error(o, rig, mapped.reference.pose, fit, landmarks.fps);
  print_json(summary);
}

void add_capture_options(CLI::App& cmd, CaptureOptions& o) {
  cmd.add_option("--model", o.model, "the landmark model: lite, full (default) or heavy (MediaPipe Pose's)");
  cmd.add_option("--threads", o.threads,
                 "threads for inference (default 1 for lite and full, 2 for heavy: the fastest on two cores)")
      ->check(CLI::Range(1, 64));
  cmd.add_option(
      "--models", o.models_dir,
      "the models' folder (default $MARIONETTE_MODELS/mediapipe-pose-..., or ~/.cache/marionette/models/..., "
      "where scripts/fetch_models.sh puts them)");
  cmd.add_option("--fps", o.fps,
                 "frames per second of a folder of images, or of keypoints without a video (default 30)");
}

struct BenchCaptureOptions {
  CaptureOptions capture;
  std::string size;  // frames scaled to WxH as they are decoded (a video's only)
  int frames = 150, repeat = 3;
};

// The whole path, timed: per frame decode and estimate (medians over every frame of every run), the fit of each
// run's frames (per frame), and the end-to-end rate those add up to.
void run_bench_capture(const BenchCaptureOptions& o) {
  PoseEstimator estimator = PoseEstimator::load(estimator_options(o.capture));
  FrameSourceOptions source_options = frame_options(o.capture);
  if (!o.size.empty()) std::tie(source_options.video.width, source_options.video.height) = parse_size(o.size);
  const Character target = load_for_command(o.capture.to);
  const MappedHumanoid mapped = map_humanoid(target.skeleton, target.clips.empty() ? nullptr : &target.clips.front(),
                                             std::nullopt, "", target.source);
  const LandmarkFitRig rig = fit_rig(target.skeleton, target, mapped.map, mapped.reference.pose);
  std::vector<double> decode, estimate, fit, found;
  int width = 0, height = 0;
  for (int run = 0; run < o.repeat; ++run) {
    const std::unique_ptr<FrameSource> source = open_frame_source(o.capture.input, source_options);
    const LandmarkPass pass = estimate_frames(estimator, *source, o.capture.fps, static_cast<std::size_t>(o.frames));
    if (pass.landmarks.frames.empty())
      throw InputError(fmt::format("{}: expected frames, found none", o.capture.input));
    width = pass.landmarks.width;
    height = pass.landmarks.height;
    decode.insert(decode.end(), pass.decode_ms.begin(), pass.decode_ms.end());
    estimate.insert(estimate.end(), pass.estimate_ms.begin(), pass.estimate_ms.end());
    LandmarkFitResult result;
    const auto start = std::chrono::steady_clock::now();
    LandmarkFitJob{.rig = &rig, .landmarks = &pass.landmarks, .options = {}, .output = &result}.run();
    fit.push_back(1e3 * seconds_since(start) / static_cast<double>(pass.landmarks.frames.size()));
    found.push_back(static_cast<double>(result.keys.keys.size()));
  }
  const double per_frame = median(decode) + median(estimate) + median(fit);
  print_json(
      {{"input", o.capture.input},
       {"size", {width, height}},
       {"model", o.capture.model},
       {"threads", o.capture.threads > 0 ? nlohmann::ordered_json(o.capture.threads)
                                         : nlohmann::ordered_json("default: 1 for lite and full, 2 for heavy")},
       {"frames", decode.size() / static_cast<std::size_t>(o.repeat)},
       {"frames_with_person", median(found)},
       {"median_ms_per_frame", {{"decode", median(decode)}, {"estimate", median(estimate)}, {"fit", median(fit)}}},
       {"frames_per_second", 1e3 / per_frame}});
}

}  // namespace

void add_bench_capture_command(CLI::App& app) {
  auto o = std::make_shared<BenchCaptureOptions>();
  auto* cmd = app.get_subcommand("bench")->add_subcommand(
      "capture", "The capture path per frame: decode, track + infer, fit; medians and the end-to-end frames/s");
  cmd->add_option("INPUT", o->capture.input, "a video, an image or a folder of images")->required();
  add_capture_options(*cmd, o->capture);
  cmd->add_option("--size", o->size, "scale a video's frames to WxH as they are decoded (640x480, say)");
  cmd->add_option("--frames", o->frames, "frames per run (default 150)")->check(CLI::Range(1, 100000));
  cmd->add_option("--repeat", o->repeat, "runs (default 3)")->check(CLI::Range(1, 100));
  cmd->add_option("--to", o->capture.to, "the humanoid fitted (default builtin:)");
  cmd->callback([o] { run_bench_capture(*o); });
}

void add_capture_command(CLI::App& app) {
  auto o = std::make_shared<CaptureOptions>();
  auto* cmd = app.add_subcommand("capture",
                                 "Markerless capture: a video, an image or a folder of images (or keypoints) to a clip "
                                 "on a humanoid");
  cmd->add_option("INPUT", o->input, "a video (any FFmpeg reads), an image (.jpg, .png, .bmp) or a folder of images");
  cmd->add_option("--keypoints", o->keypoints,
                  "another estimator's keypoints instead of ours: COCO-17 results JSON, OpenPose BODY_25 JSON (a file "
                  "or a folder of them) or a landmarks file of ours");
  cmd->add_option("--format", o->format,
                  "the keypoints' format: coco, openpose or mediapipe (default: from the content)");
  cmd->add_option("--size", o->size, "WxH of the images the keypoints came from, without INPUT");
  add_capture_options(*cmd, *o);
  cmd->add_option("--to", o->to, "the humanoid to animate: any character file, or builtin: (default)");
  cmd->add_option("--map", o->map, "the target's humanoid map (default: found, or FILE.humanoid.json beside it)");
  cmd->add_option("--prior", o->prior, "a pose prior (PRIOR.json from `prior learn`) the fit follows (default none)");
  cmd->add_option("--prior-weight", o->prior_weight, "the prior's weight (default 1)")->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--fov", o->fov, "the camera's vertical field of view in degrees (default 55)");
  cmd->add_flag("--no-filter", o->no_filter, "no One Euro filter on the landmarks");
  cmd->add_flag("--no-foot-lock", o->no_foot_lock, "feet not locked during contacts");
  cmd->add_flag("--no-resolve", o->no_resolve,
                "world landmarks fitted as the estimator reads them: no choice of the body's front and back or of "
                "the limbs' depths over the clip");
  cmd->add_flag("--image-only", o->image_only, "fit the image landmarks alone, ignoring world landmarks");
  cmd->add_option("--person-lengths", o->person_lengths,
                  "U: a rig for the person, --to's with its arms and legs the clip's median lengths (U: the rig's "
                  "units per metre, 100 for builtin:); written without its skin")
      ->check(CLI::Range(1e-6, 1e6));
  cmd->add_option("--landmarks", o->landmarks, "also write the landmarks, OUT.json (MediaPipe's 33 per frame)");
  cmd->add_option("--overlay", o->overlay,
                  "also draw the landmarks and the fitted skeleton on each frame: OUT_%04d.png");
  cmd->add_option(
      "--truth", o->truth,
      "a clip of the true motion (on --to or retargeted onto it): prints the limb joints' PA-MPJPE against it");
  cmd->add_option("--out", o->out, "OUT.bvh or OUT.glb, written atomically")->required();
  cmd->callback([o] { run_capture(*o); });
}

}  // namespace marionette::cli
