#include "app/app.hpp"

#include <algorithm>
#include <optional>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <fmt/format.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include "app/controls.hpp"
#include "app/files.hpp"
#include "app/gui.hpp"
#include "app/play_mode.hpp"
#include "app/retarget_panel.hpp"
#include "app/state.hpp"
#include "app/timeline.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/project/document.hpp"
#include "marionette/render/offscreen.hpp"
#include "marionette/render/timers.hpp"

namespace marionette::app {
namespace {

std::string last_glfw_error = "unknown GLFW error";

void record_glfw_error(int, const char* description) { last_glfw_error = description; }

// GLFW and its window, ended in reverse order.
class Window {
 public:
  Window(int width, int height) {
    glfwSetErrorCallback(record_glfw_error);
    if (glfwInit() != GLFW_TRUE)
      throw WindowError(
          fmt::format("no display to open a window on ({}); `marionette render FILE --out OUT.png` "
                      "draws images without one",
                      last_glfw_error));
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    window_ = glfwCreateWindow(width, height, "Marionette", nullptr, nullptr);
    if (window_ == nullptr) {
      glfwTerminate();
      throw WindowError(
          fmt::format("could not open an OpenGL 3.3 core window ({}); `marionette render FILE "
                      "--out OUT.png` draws images without one",
                      last_glfw_error));
    }
    glfwMakeContextCurrent(window_);
  }
  ~Window() {
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;
  GLFWwindow* get() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

class Gui {
 public:
  explicit Gui(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the working folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);  // chains to the callbacks installed before it
    ImGui_ImplOpenGL3_Init("#version 330 core");
  }
  ~Gui() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  Gui(const Gui&) = delete;
  Gui& operator=(const Gui&) = delete;
};

// What the GLFW callbacks reach through the window's user pointer.
struct Session {
  AppState state;
  Pointer pointer;
};

Session& session(GLFWwindow* window) { return *static_cast<Session*>(glfwGetWindowUserPointer(window)); }

void install_callbacks(GLFWwindow* window) {
  glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int mods) {
    if (action != GLFW_RELEASE && !ImGui::GetIO().WantCaptureKeyboard) on_key(session(w).state, key, mods);
  });
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int) {
    Session& s = session(w);
    double x = 0.0, y = 0.0;
    glfwGetCursorPos(w, &x, &y);
    if (action == GLFW_PRESS && !ImGui::GetIO().WantCaptureMouse) {
      // The right button on a joint drags it (IK); elsewhere it dollies as before.
      // (Not in play mode, where the character shown may not be the file's.)
      if (button != GLFW_MOUSE_BUTTON_RIGHT || s.state.play.active || !ik_begin_drag(s.state, x, y))
        on_mouse_press(s.pointer, button, x, y);
    } else if (action == GLFW_RELEASE && s.pointer.button == button) {
      on_mouse_release(s.state, s.pointer);
    }
    if (action == GLFW_RELEASE && button == GLFW_MOUSE_BUTTON_RIGHT) ik_end_drag(s.state);
  });
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) {
    Session& s = session(w);
    const bool shift =
        glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
    if (!ik_drag_to(s.state, x, y, shift)) on_mouse_move(s.state, s.pointer, x, y);
  });
  glfwSetScrollCallback(window, [](GLFWwindow* w, double, double dy) {
    if (!ImGui::GetIO().WantCaptureMouse && !ik_push(session(w).state, dy)) on_scroll(session(w).state, dy);
  });
  glfwSetDropCallback(window, [](GLFWwindow* w, int count, const char** paths) {
    if (count > 0) session(w).state.open_request = paths[0];
  });
}

void open_file(AppState& state, const std::string& spec) {
  try {
    Document document = open_document(spec);
    auto character = std::make_unique<AnimatedCharacter>(std::move(document.character));
    for (const std::string& w : character->character().warnings) fmt::print(stderr, "{}\n", w);
    state.character = std::move(character);
    ++state.character_generation;
    // Play mode retargets onto the file open: onto the new one now.
    if (state.play.database && state.play.shown == PlayCharacter::Loaded)
      show_play_character(state, PlayCharacter::Loaded);
    state.overrides.clear();
    ik_on_character_changed(state);
    retarget_on_character_changed(state);
    state.selected_joint = 0;
    state.playback.clip = 0;
    state.playback.time = 0.0;
    timeline_on_character_changed(state, spec, std::move(document.project));
    state.frame_camera = true;
    state.error.clear();
    state.path_field = spec;
    std::error_code error;
    const std::filesystem::path absolute = std::filesystem::absolute(spec, error);
    remember_file(state.recent, spec == kBuiltinSpec || error ? spec : absolute.string());
    fmt::print(stderr, "marionette: opened {}\n", spec);
  } catch (const std::exception& e) {
    state.error = e.what();
    fmt::print(stderr, "marionette: {}\n", e.what());
  }
}

void advance(AppState& state, double seconds) {
  Playback& p = state.playback;
  const double duration = playback_duration(state);
  if (!p.animate || duration <= 0.0) return;
  p.time += seconds * std::exp2(p.speed_exponent);
  if (p.loop) {
    p.time = std::fmod(p.time, duration);
  } else if (p.time >= duration) {
    p.time = duration;
    p.animate = false;
  }
}

// The CPU stages of the frame; returns the milliseconds of CPU skinning (0 in the GPU and skeleton views).
double pose_character(AppState& state) {
  AnimatedCharacter& c = *shown_character(state);
  if (state.play.active)
    c.update(play_pose_request(state));
  else
    c.update({state.playback.clip, state.playback.time, state.playback.loop ? WrapMode::Loop : WrapMode::Clamp,
              state.bind_pose, &state.overrides, &state.timeline.clip, retarget_pose(state)});
  const View view = state.draw.view;
  if (!is_skin_view(view) || is_gpu_view(view) || c.meshes().empty()) return 0.0;
  return 1e3 * c.skin_on_cpu(view_method(view));
}

// `scene` (window coordinates) in framebuffer pixels, which differ on a high-DPI screen.
Viewport framebuffer_viewport(GLFWwindow* window, const Viewport& scene) {
  int window_width = 0, window_height = 0, width = 0, height = 0;
  glfwGetWindowSize(window, &window_width, &window_height);
  glfwGetFramebufferSize(window, &width, &height);
  const double sx = window_width > 0 ? static_cast<double>(width) / window_width : 1.0;
  const double sy = window_height > 0 ? static_cast<double>(height) / window_height : 1.0;
  const auto scaled = [](int v, double s) { return static_cast<int>(std::lround(v * s)); };
  return {scaled(scene.x, sx), height - scaled(scene.y + scene.height, sy), scaled(scene.width, sx),
          scaled(scene.height, sy)};
}

std::string window_title(const AppState& state) {
  if (!state.character) return "Marionette";
  const std::string& source = state.character->character().source;
  return fmt::format("Marionette - {} - {}{}", std::filesystem::path(source).filename().string(),
                     view_name(state.draw.view), state.play.active ? " - play" : "");
}

void smooth(double& average, double sample) { average = average == 0.0 ? sample : 0.9 * average + 0.1 * sample; }

void place_camera(AppState& state) {
  OrbitCamera& camera = state.camera;
  const AnimatedCharacter& character = *shown_character(state);
  Eigen::AlignedBox3d framing = character.framing_bounds();
  Eigen::Vector3f root = character.world_root().cast<float>();
  // Play mode's ground point, or a retargeted clip's hips: a glTF's first joint may be a node above the hips
  // that never moves.
  const std::optional<Eigen::Vector3d> followed =
      state.play.active ? std::optional(play_world_root(state)) : retarget_world_hips(state);
  if (followed) {
    Eigen::Vector3d shift = *followed - character.world_bounds().center();
    shift.y() = 0.0;
    framing = character.world_bounds().translated(shift);
    root = followed->cast<float>();
  }
  if (state.frame_camera) {
    camera.frame(framing.cast<float>(), state.scene.aspect());
    state.follow_offset = camera.target - root;
    state.frame_camera = false;
  }
  if (state.follow) {
    camera.target.x() = root.x() + state.follow_offset.x();
    camera.target.z() = root.z() + state.follow_offset.z();
  }
}

// The renderer holds one character's meshes: the one shown, uploaded again when it changes.
struct Uploaded {
  const AnimatedCharacter* character = nullptr;
  int generation = -1;
};

// The scene's part of a frame, drawn through a multisampled target when anti-aliasing.
class SceneView {
 public:
  void draw(AppState& state, Renderer& renderer, const Viewport& viewport) {
    const AnimatedCharacter& character = *shown_character(state);
    smooth(state.timings.cpu_skinning, pose_character(state));
    state.draw.selected_joint = state.play.active ? -1 : state.selected_joint;
    state.draw.overlay = state.play.active ? &state.play.overlay : nullptr;
    if (state.antialias && (!target_ || target_->width() != viewport.width || target_->height() != viewport.height))
      target_.emplace(viewport.width, viewport.height, 4);
    timer_.begin();
    if (state.antialias) {
      target_->bind();
      renderer.draw(character, state.camera, state.draw, {0, 0, viewport.width, viewport.height});
      target_->resolve_to_window(viewport);
    } else {
      renderer.draw(character, state.camera, state.draw, viewport);
    }
    timer_.end();
    smooth(state.timings.gpu, timer_.milliseconds());
  }

  Uploaded uploaded;

 private:
  std::optional<OffscreenTarget> target_;
  GpuTimer timer_;
};

// The renderer's clear colour, for the parts of the window around the scene.
const ImVec4 kSceneBackground(0.17f, 0.18f, 0.20f, 1.0f);

void clear(const Viewport& area, const ImVec4& colour) {
  glScissor(area.x, area.y, area.width, area.height);
  glEnable(GL_SCISSOR_TEST);
  glClearColor(colour.x, colour.y, colour.z, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
}

void upload_shown_character(AppState& state, Renderer& renderer, Uploaded& uploaded) {
  const AnimatedCharacter* shown = shown_character(state);
  if (shown == nullptr || (shown == uploaded.character && state.character_generation == uploaded.generation)) return;
  renderer.set_character(*shown);
  uploaded = {shown, state.character_generation};
}

void draw_frame(AppState& state, Renderer& renderer, SceneView& scene, GLFWwindow* window, GuiContext& context,
                double seconds) {
  glfwGetWindowSize(window, &context.width, &context.height);
  poll_capture(state);
  const int panel = state.show_gui ? std::min(kPanelWidth, context.width / 2) : 0;
  // The scene: right of the panel, above the timeline strip (as tall as it was last frame).
  const int strip = state.show_gui && state.character ? std::min(state.timeline.strip_height, context.height / 2) : 0;
  state.scene = {panel, 0, context.width - panel, context.height - strip};
  // The panel draws no background of its own: its column is cleared in its colour, which on llvmpipe saves
  // blending a third of the window every frame.
  clear(framebuffer_viewport(window, {0, 0, panel, context.height}), ImGui::GetStyle().Colors[ImGuiCol_WindowBg]);
  clear(framebuffer_viewport(window, {panel, state.scene.height, state.scene.width, strip}), kSceneBackground);
  if (state.character && state.scene.width > 0 && state.scene.height > 0) {
    if (state.play.active)
      update_play_mode(state, read_play_controls(window, !ImGui::GetIO().WantCaptureKeyboard), seconds);
    else
      advance(state, seconds);
    upload_shown_character(state, renderer, scene.uploaded);
    place_camera(state);
    ik_solve_drag(state);
    context.difference_range = renderer.difference_range();
    scene.draw(state, renderer, framebuffer_viewport(window, state.scene));
  } else {
    clear(framebuffer_viewport(window, state.scene), kSceneBackground);
  }
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  draw_gui(state, context);
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace

void run_app(const AppOptions& options) {
  Window window(options.width, options.height);
  GLFWwindow* w = window.get();
  glfwSwapInterval(options.quit_after > 0.0 ? 0 : 1);
  Session s;
  AppState& state = s.state;
  state.draw.view = options.view;
  state.recent = load_recent_files();
  glfwSetWindowUserPointer(w, &s);
  install_callbacks(w);
  const Gui gui(w);
  Renderer renderer;
  SceneView scene;
  GuiContext context{0, 0, reinterpret_cast<const char*>(glGetString(GL_RENDERER)), 0.0};
  state.antialias = !gl::software_renderer();
  open_file(state, options.file);
  if (!options.clip_file.empty()) open_retarget_clip(state, options.clip_file);
  if (!options.match.empty()) load_play_database(state, options.match);
  for (const std::string& prior : options.priors) ik_load_prior(state, prior);
  if (options.play) toggle_play_mode(state);
  if (!options.video.empty()) open_capture_video(state, options.video);
  if (options.capture) start_capture(state);

  std::string title;
  double last = glfwGetTime();
  const double start = last, cpu_start = process_cpu_seconds();
  long frames = 0;
  while (glfwWindowShouldClose(w) == GLFW_FALSE && !state.quit) {
    glfwPollEvents();
    if (state.open_request) {
      const std::string spec = std::move(*state.open_request);
      state.open_request.reset();
      open_file(state, spec);
    }
    const double now = glfwGetTime();
    smooth(state.timings.frame, 1e3 * (now - last));
    draw_frame(state, renderer, scene, w, context, now - last);
    last = now;
    if (const std::string t = window_title(state); t != title) glfwSetWindowTitle(w, (title = t).c_str());
    glfwSwapBuffers(w);
    ++frames;
    if (options.quit_after > 0.0 && now - start >= options.quit_after) break;
  }
  if (options.quit_after > 0.0) {
    if (options.capture) wait_for_capture(state);  // what was captured, not how far it got in the time
    const double seconds = glfwGetTime() - start;
    nlohmann::ordered_json out = {
        {"view", view_name(state.draw.view)},
        {"frames", frames},
        {"seconds", seconds},
        {"fps", static_cast<double>(frames) / seconds},
        {"process_cpu_ms_per_frame", 1e3 * (process_cpu_seconds() - cpu_start) / static_cast<double>(frames)},
        {"renderer", context.renderer},
        {"vertices", state.character ? state.character->vertex_count() : 0}};
    if (state.play.database) {
      const PlayMode& p = state.play;
      out["play"] = {{"active", p.active},
                     {"travelled", p.travelled},
                     {"leg_length", p.database->leg_length},
                     {"searches", p.state.searches},
                     {"transitions", p.state.transitions},
                     {"character", play_character_name(p.shown)},
                     {"style", p.database->styles.empty() ? "" : p.database->styles[p.style]}};
    }
    if (const CapturePanel& c = state.capture; c.video || !c.error.empty())
      out["capture"] = {{"video", c.video ? c.video->path : ""},
                        {"frames", c.video ? c.video->frames.size() : 0},
                        {"captured", c.landmarks ? c.landmarks->frames.size() : 0},
                        {"running", c.work != nullptr},
                        {"keys", state.timeline.clip.keys.size()},
                        {"error", c.error}};
    if (const RetargetPanel& r = state.retarget; r.source)
      out["retarget"] = {{"clip_file", r.source->source}, {"playing", retarget_playing(state)}, {"error", r.error}};
    fmt::print("{}\n", out.dump());
  }
}

}  // namespace marionette::app
