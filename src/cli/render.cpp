// `marionette render`: images without a window (EGL on a GPU or on Mesa's surfaceless platform, else a hidden
// GLFW window), and `marionette bench render`: CPU skinning plus upload against GPU skinning, per frame.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/character/builtin_skin.hpp"
#include "marionette/math/transform.hpp"
#include "marionette/render/context.hpp"
#include "marionette/render/offscreen.hpp"
#include "marionette/render/renderer.hpp"
#include "marionette/render/timers.hpp"

namespace marionette::cli {
namespace {

const std::vector<std::string> kContextNames = {"auto", "egl-device", "egl-surfaceless", "glfw"};

struct RenderOptions {
  std::string file;
  std::string clip;
  std::string clip_file;
  std::optional<double> time;
  std::optional<double> frame;
  std::string frames;  // A:B:STEP
  int turntable = 0;
  double yaw = 0, pitch = 0;  // degrees, the camera turned from the framing view
  std::string view;           // skeleton, skin, weights, difference; default skin where there is one
  std::string skinning = "gpu";
  std::string method = "lbs";
  std::string size = "1280x720";
  bool bind_pose = false;
  int samples = 4;
  std::string context = "auto";
  std::string out;
};

// One image: the clip time, the camera's turn from the framing view, and the file.
struct Shot {
  double time = 0.0;
  double turn = 0.0;
  std::string path;
};

double frame_time(const Character& c, std::optional<int> clip) {
  const ChannelClip* channels = clip ? c.clips[static_cast<std::size_t>(*clip)].channels() : nullptr;
  return channels ? channels->frame_time : 1.0 / kKeyframedClipFps;
}

std::vector<Shot> plan_shots(const RenderOptions& o, const Character& c, std::optional<int> clip) {
  const bool sequence = !o.frames.empty() || o.turntable > 0;
  const bool numbered = number_field(o.out).begin != std::string::npos;
  if (sequence && !numbered)
    throw UsageError(fmt::format("render: a sequence needs a %04d in --out for the number, found \"{}\"", o.out));
  if (!sequence && numbered) throw UsageError("render: a %d in --out needs --frames or --turntable");
  const double dt = frame_time(c, clip);
  const double time = o.time ? *o.time : o.frame ? *o.frame * dt : 0.0;
  std::vector<Shot> shots;
  if (o.turntable > 0) {
    for (int i = 0; i < o.turntable; ++i) shots.push_back({time, 2 * kPi * i / o.turntable, sequence_path(o.out, i)});
  } else if (!o.frames.empty()) {
    std::vector<std::optional<int>> parts;
    for (std::string_view rest = o.frames;;) {
      const std::size_t colon = rest.find(':');
      parts.push_back(parse_int(rest.substr(0, colon)));
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
    const bool valid =
        (parts.size() == 2 || parts.size() == 3) && std::ranges::all_of(parts, [](auto p) { return p.has_value(); });
    const int step = valid && parts.size() == 3 ? *parts[2] : 1;
    if (!valid || *parts[0] < 0 || *parts[1] < *parts[0] || step <= 0)
      throw UsageError(fmt::format(
          "render: expected --frames A:B or A:B:STEP with 0 <= A <= B and STEP > 0, found \"{}\"", o.frames));
    for (int f = *parts[0]; f <= *parts[1]; f += step) shots.push_back({f * dt, 0.0, sequence_path(o.out, f)});
  } else {
    shots.push_back({time, 0.0, o.out});
  }
  return shots;
}

DrawSettings draw_settings(const RenderOptions& o, bool has_skin) {
  const std::string view = o.view.empty() ? (has_skin ? "skin" : "skeleton") : o.view;
  DrawSettings s;
  s.selected_joint = -1;
  s.joint_axes = view == "skeleton";
  if (view == "skeleton") return s;
  if (!has_skin) throw UsageError(fmt::format("render: {} has no skinned meshes for --view {}", o.file, view));
  const bool gpu = o.skinning == "gpu", dqs = o.method == "dqs";
  s.view = gpu ? (dqs ? View::GpuDualQuaternion : View::GpuLinear) : (dqs ? View::CpuDualQuaternion : View::CpuLinear);
  s.shading = view == "weights" ? Shading::Weights : view == "difference" ? Shading::Difference : Shading::Lit;
  return s;
}

std::optional<ContextKind> context_kind(const std::string& name) {
  return name == "auto" ? std::nullopt : parse_context_kind(name);
}

void run_render(const RenderOptions& o) {
  require_extension("--out", o.out, {".png"});
  const auto [width, height] = parse_size(o.size);
  AnimatedCharacter character(load_for_command(o.file, o.clip_file));
  const Character& c = character.character();
  const std::optional<int> clip = select_clip(c, o.clip);
  const DrawSettings settings = draw_settings(o, !c.meshes.empty());
  const std::vector<Shot> shots = plan_shots(o, c, clip);

  std::optional<HeadlessContext> context;
  try {
    context.emplace(context_kind(o.context));
  } catch (const std::runtime_error& e) {
    throw UsageError(fmt::format("render: {}", e.what()));
  }
  Renderer renderer;
  renderer.set_character(character);
  const OffscreenTarget target(width, height, o.samples);
  OrbitCamera camera;
  const auto start = std::chrono::steady_clock::now();
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  for (const Shot& shot : shots) {
    character.update({clip.value_or(0), shot.time, WrapMode::Clamp, o.bind_pose, nullptr});
    if (is_skin_view(settings.view) && !is_gpu_view(settings.view)) character.skin_on_cpu(view_method(settings.view));
    // Framed on each shot, so that a walk stays in view; turned for a turntable and by --yaw and --pitch.
    camera.frame(character.framing_bounds().cast<float>(), static_cast<float>(width) / static_cast<float>(height));
    camera.orbit(static_cast<float>(shot.turn + o.yaw * kPi / 180), static_cast<float>(o.pitch * kPi / 180));
    target.bind();
    renderer.draw(character, camera, settings, {0, 0, width, height});
    write_png(shot.path, target.read());
    files.push_back(shot.path);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const nlohmann::ordered_json summary = {{"renderer", context->description()},
                                          {"size", {width, height}},
                                          {"ms_per_image", 1e3 * seconds / static_cast<double>(shots.size())},
                                          {"files", files}};
  print_json(summary);
}

// The built-in humanoid and walk with a skin of about `vertices` vertices: the surface's vertex count goes
// as 1 / cell^2, so one coarse build sets the cell.
Character benchmark_character(std::size_t vertices) {
  Character c = builtin_character();
  const std::vector<FleshSegment> flesh = builtin_flesh(c.skeleton);
  constexpr double kTrialCell = 3.0;
  const double trial = static_cast<double>(build_skin(c.skeleton, flesh, kTrialCell).vertex_count());
  c.meshes = {build_skin(c.skeleton, flesh, kTrialCell * std::sqrt(trial / static_cast<double>(vertices)))};
  c.source = fmt::format("builtin: with a {}-vertex skin", c.meshes[0].vertex_count());
  return c;
}

// Frames of one view, each to the end of the GPU's work (glFinish), over `seconds` after a warm-up: the
// medians of the whole frame, of its CPU skinning, of the draw call on the CPU (with the CPU views' upload of
// the skinned vertices) and of the GPU's time (timer queries), and the process's CPU time per frame.
nlohmann::ordered_json bench_view(AnimatedCharacter& character, Renderer& renderer, const OffscreenTarget& target,
                                  const OrbitCamera& camera, View view, double seconds) {
  DrawSettings settings;
  settings.view = view;
  GpuTimer timer;
  std::vector<double> frame_ms, skinning_ms, draw_ms, gpu_ms, cpu_ms;
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };
  for (int i = 0; elapsed() < seconds * 1.2 || frame_ms.size() < 11; ++i) {
    const auto frame_start = clock::now();
    const double cpu_start = process_cpu_seconds();
    character.update({0, 0.037 * i, WrapMode::Loop, false, nullptr});
    const bool cpu = is_skin_view(view) && !is_gpu_view(view);
    const double skinning = cpu ? character.skin_on_cpu(view_method(view)) : 0.0;
    target.bind();
    timer.begin();
    const auto draw_start = clock::now();
    renderer.draw(character, camera, settings, {0, 0, target.width(), target.height()});
    const double draw = std::chrono::duration<double>(clock::now() - draw_start).count();
    timer.end();
    glFinish();
    const double frame = std::chrono::duration<double>(clock::now() - frame_start).count();
    const double cpu_time = process_cpu_seconds() - cpu_start;
    if (elapsed() < seconds * 0.2) continue;  // warm-up
    cpu_ms.push_back(1e3 * cpu_time);
    frame_ms.push_back(1e3 * frame);
    skinning_ms.push_back(1e3 * skinning);
    draw_ms.push_back(1e3 * draw);
    gpu_ms.push_back(timer.milliseconds());
  }
  return {{"frame_ms", median(frame_ms)},    {"fps", 1e3 / median(frame_ms)}, {"cpu_skinning_ms", median(skinning_ms)},
          {"draw_call_ms", median(draw_ms)}, {"gpu_ms", median(gpu_ms)},      {"process_cpu_ms", median(cpu_ms)},
          {"frames", frame_ms.size()}};
}

struct BenchRenderOptions {
  std::string file;
  std::size_t vertices = 100000;
  double seconds = 2.0;
  std::string size = "1280x720";
  std::optional<int> samples;
  std::string context = "auto";
};

void run_bench_render(const BenchRenderOptions& o) {
  const auto [width, height] = parse_size(o.size);
  AnimatedCharacter character(o.file.empty() ? benchmark_character(o.vertices) : load_for_command(o.file));
  if (character.meshes().empty()) throw UsageError(fmt::format("bench render: {} has no skinned meshes", o.file));
  std::optional<HeadlessContext> context;
  try {
    context.emplace(context_kind(o.context));
  } catch (const std::runtime_error& e) {
    throw UsageError(fmt::format("bench render: {}", e.what()));
  }
  Renderer renderer;
  renderer.set_character(character);
  // As the app draws: multisampled on a GPU, not on llvmpipe.
  const int samples = o.samples.value_or(gl::software_renderer() ? 0 : 4);
  const OffscreenTarget target(width, height, samples);
  OrbitCamera camera;
  camera.frame(character.world_bounds().cast<float>(), static_cast<float>(width) / static_cast<float>(height));
  nlohmann::ordered_json out = {{"source", character.character().source},
                                {"vertices", character.vertex_count()},
                                {"renderer", context->description()},
                                {"size", {width, height}},
                                {"samples", samples}};
  for (View view : {View::CpuLinear, View::GpuLinear, View::CpuDualQuaternion, View::GpuDualQuaternion, View::Skeleton})
    out[std::string(view_name(view))] = bench_view(character, renderer, target, camera, view, o.seconds);
  print_json(out);
}

}  // namespace

std::pair<int, int> parse_size(const std::string& text) {
  const std::size_t x = text.find('x');
  const auto w = parse_int(std::string_view(text).substr(0, x));
  const auto h = x == std::string::npos ? std::nullopt : parse_int(std::string_view(text).substr(x + 1));
  if (!w || !h || *w < 16 || *h < 16 || *w > 16384 || *h > 16384)
    throw UsageError(fmt::format("expected a size WxH from 16x16 to 16384x16384, found \"{}\"", text));
  return {*w, *h};
}

void add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  auto* cmd = app.add_subcommand("render", "Render FILE to PNG without a window (EGL, or a hidden GLFW window)");
  cmd->add_option("FILE", o->file, "any supported file, or builtin:")->required();
  add_clip_option(*cmd, o->clip);
  add_clip_file_option(*cmd, o->clip_file);
  auto time_value = std::make_shared<double>(0.0), frame_value = std::make_shared<double>(0.0);
  auto* time = cmd->add_option("--time", *time_value, "seconds into the clip (default 0; clamped to its duration)");
  auto* frame =
      cmd->add_option("--frame", *frame_value, "frame F of a BVH clip; for keyframed clips the time F / 30 s");
  auto* frames = cmd->add_option("--frames", o->frames, "A:B[:STEP]: frames A to B, one PNG each, numbered by frame");
  auto* turntable = cmd->add_option("--turntable", o->turntable, "N views around the character, numbered 0 to N-1")
                        ->check(CLI::Range(1, 100000));
  time->excludes(frame)->excludes(frames);
  frame->excludes(frames);
  turntable->excludes(frames);
  cmd->add_option("--yaw", o->yaw, "degrees the camera turns about the vertical from the framing view (default 0)")
      ->check(CLI::Range(-360.0, 360.0));
  cmd->add_option("--pitch", o->pitch, "degrees the camera rises (above 0) or sinks from the framing view (default 0)")
      ->check(CLI::Range(-80.0, 80.0));
  cmd->add_option("--view", o->view,
                  "skeleton, skin (lit), weights or difference (|LBS - DQS|); default skin, or "
                  "skeleton for a file without one")
      ->check(CLI::IsMember({"skeleton", "skin", "weights", "difference"}));
  cmd->add_option("--skinning", o->skinning, "gpu (vertex shader, default) or cpu")
      ->check(CLI::IsMember({"cpu", "gpu"}));
  cmd->add_option("--method", o->method, "lbs (linear blend, default) or dqs (dual quaternions)")
      ->check(CLI::IsMember({"lbs", "dqs"}));
  cmd->add_option("--size", o->size, "image size WxH (default 1280x720)");
  cmd->add_flag("--bind-pose", o->bind_pose, "the skin as bound, ignoring the clip");
  cmd->add_option("--samples", o->samples, "multisampling, samples per pixel (default 4; 0 for none)")
      ->check(CLI::Range(0, 16));
  cmd->add_option("--context", o->context, "auto (default), egl-device, egl-surfaceless or glfw")
      ->check(CLI::IsMember(kContextNames));
  cmd->add_option("--out", o->out,
                  "OUT.png, written atomically; with --frames or --turntable a %04d in it numbers "
                  "the images")
      ->required();
  cmd->callback([=] {
    if (time->count() > 0) o->time = *time_value;
    if (frame->count() > 0) o->frame = *frame_value;
    run_render(*o);
  });
}

void add_bench_render_command(CLI::App& app) {
  auto o = std::make_shared<BenchRenderOptions>();
  auto* cmd = app.get_subcommand("bench")->add_subcommand(
      "render", "Per frame, offscreen: CPU skinning + upload + draw against GPU skinning + draw, LBS and DQS");
  cmd->add_option("FILE", o->file, "a character with a skin (default: the built-in one with a --vertices skin)");
  cmd->add_option("--vertices", o->vertices, "vertices of the built-in skin (default 100000)");
  cmd->add_option("--seconds", o->seconds, "time to spend measuring each view (default 2)");
  cmd->add_option("--size", o->size, "image size WxH (default 1280x720)");
  auto samples = std::make_shared<int>(0);
  auto* samples_option =
      cmd->add_option("--samples", *samples, "multisampling (default as the app: 4 on a GPU, 0 on llvmpipe)")
          ->check(CLI::Range(0, 16));
  cmd->add_option("--context", o->context, "auto (default), egl-device, egl-surfaceless or glfw")
      ->check(CLI::IsMember(kContextNames));
  cmd->callback([=] {
    if (samples_option->count() > 0) o->samples = *samples;
    run_bench_render(*o);
  });
}

}  // namespace marionette::cli
