#include "app/timeline.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <exception>
#include <filesystem>
#include <stdexcept>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/controls.hpp"
#include "app/state.hpp"
#include "marionette/animation/bake.hpp"
#include "marionette/animation/limits.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/project/project.hpp"

namespace marionette::app {
namespace {

constexpr double kDefaultLength = 4.0;  // seconds, for a character without a clip
constexpr float kStripHeight = 34.0f;
constexpr float kStripPad = 8.0f;       // room at the ends of the strip for a key's marker
constexpr float kKeyPickRadius = 7.0f;  // pixels

void report(Timeline& t, std::string message, bool error) {
  t.message = std::move(message);
  t.message_is_error = error;
}

// The frame nearest `time` at the clip's frame rate: keys dragged onto frames bake to BVH exactly.
double snap_to_frame(const RawPoseKeys& clip, double time) { return std::round(time * clip.fps) / clip.fps; }

bool has_clip(const AppState& state) {
  const Character& c = state.character->character();
  return state.playback.clip >= 0 && state.playback.clip < static_cast<int>(c.clips.size());
}

void set_loop(AppState& state, bool loop) {
  state.timeline.clip.loop = loop;
  state.playback.loop = loop;
}

// Ticks every second (every 10 or 100 s for long clips) with their times, the keys as diamonds and the playhead.
void draw_strip(AppState& state, double span) {
  Timeline& t = state.timeline;
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = std::max(ImGui::GetContentRegionAvail().x, 4.0f * kStripPad);
  ImGui::InvisibleButton("##strip", ImVec2(width, kStripHeight));
  const float usable = width - 2.0f * kStripPad;
  const auto x_of = [&](double time) { return origin.x + kStripPad + static_cast<float>(time / span) * usable; };
  const auto time_of = [&](float x) {
    return std::clamp(static_cast<double>((x - origin.x - kStripPad) / usable) * span, 0.0, span);
  };
  const float mid = origin.y + kStripHeight * 0.5f;

  const float mouse_x = ImGui::GetIO().MousePos.x;
  if (ImGui::IsItemActivated()) {
    // Press: on a key selects it (and a drag moves it), elsewhere moves the playhead.
    int nearest = -1;
    float best = kKeyPickRadius;
    for (int k = 0; k < static_cast<int>(t.clip.keys.size()); ++k)
      if (const float d = std::abs(x_of(t.clip.keys[static_cast<std::size_t>(k)].time) - mouse_x); d <= best)
        best = d, nearest = k;
    t.selected = nearest;
    t.dragging = nearest >= 0;
    if (nearest >= 0)
      state.playback.time = t.clip.keys[static_cast<std::size_t>(nearest)].time;
    else
      state.playback.time = time_of(mouse_x);
  } else if (ImGui::IsItemActive()) {
    if (!t.dragging) {
      state.playback.time = time_of(mouse_x);
    } else if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f)) {
      t.selected = move_key(t.clip, t.selected, std::min(snap_to_frame(t.clip, time_of(mouse_x)), span));
      state.playback.time = t.clip.keys[static_cast<std::size_t>(t.selected)].time;
    }
  }
  if (ImGui::IsItemDeactivated()) t.dragging = false;

  draw->AddRectFilled(origin, ImVec2(origin.x + width, origin.y + kStripHeight), IM_COL32(38, 40, 46, 230), 3.0f);
  double step = 1.0;
  while (span / step > 40.0) step *= 10.0;
  for (double s = 0.0; s <= span + 1e-9; s += step) {
    const float x = x_of(s);
    draw->AddLine(ImVec2(x, origin.y + kStripHeight - 8.0f), ImVec2(x, origin.y + kStripHeight),
                  IM_COL32(120, 120, 130, 255));
    draw->AddText(ImVec2(x + 2.0f, origin.y), IM_COL32(140, 140, 150, 255), fmt::format("{:g}", s).c_str());
  }
  if (t.clip.length < span) {  // keys past the set length extend the clip: shade that part
    draw->AddRectFilled(ImVec2(x_of(t.clip.length), origin.y), ImVec2(origin.x + width, origin.y + kStripHeight),
                        IM_COL32(90, 60, 40, 120));
  }
  for (int k = 0; k < static_cast<int>(t.clip.keys.size()); ++k) {
    const PoseKey& key = t.clip.keys[static_cast<std::size_t>(k)];
    const float x = x_of(key.time), r = k == t.selected ? 7.0f : 5.5f;
    const ImU32 colour = k == t.selected                                 ? IM_COL32(255, 200, 60, 255)
                         : key.interpolation == KeyInterpolation::Step   ? IM_COL32(200, 110, 110, 255)
                         : key.interpolation == KeyInterpolation::Linear ? IM_COL32(120, 190, 240, 255)
                                                                         : IM_COL32(140, 230, 140, 255);
    draw->AddQuadFilled(ImVec2(x, mid - r), ImVec2(x + r, mid), ImVec2(x, mid + r), ImVec2(x - r, mid), colour);
  }
  const float head = x_of(std::clamp(state.playback.time, 0.0, span));
  draw->AddLine(ImVec2(head, origin.y), ImVec2(head, origin.y + kStripHeight), IM_COL32(255, 90, 70, 255), 2.0f);
}

void selected_key_controls(AppState& state) {
  Timeline& t = state.timeline;
  if (t.selected < 0 || t.selected >= static_cast<int>(t.clip.keys.size())) {
    t.selected = -1;
    ImGui::TextDisabled("no key selected: click one on the strip");
    return;
  }
  PoseKey& key = t.clip.keys[static_cast<std::size_t>(t.selected)];
  ImGui::Text("Key %d", t.selected + 1);
  ImGui::SameLine();
  double time = key.time;
  ImGui::SetNextItemWidth(90.0f);
  if (ImGui::InputDouble("s##keytime", &time, 0.0, 0.0, "%.3f", ImGuiInputTextFlags_EnterReturnsTrue))
    t.selected = move_key(t.clip, t.selected, time);
  PoseKey& moved = t.clip.keys[static_cast<std::size_t>(t.selected)];
  constexpr KeyInterpolation kKinds[] = {KeyInterpolation::Step, KeyInterpolation::Linear, KeyInterpolation::Spline};
  for (KeyInterpolation kind : kKinds) {
    ImGui::SameLine();
    if (ImGui::RadioButton(std::string(key_interpolation_name(kind)).c_str(), moved.interpolation == kind))
      moved.interpolation = kind;
  }
  ImGui::SameLine();
  ImGui::Checkbox("Ease in", &moved.ease_in);
  ImGui::SameLine();
  ImGui::Checkbox("Ease out", &moved.ease_out);
}

void clip_controls(AppState& state) {
  Timeline& t = state.timeline;
  double length = t.clip.length, fps = t.clip.fps;
  ImGui::SetNextItemWidth(80.0f);
  if (ImGui::InputDouble("Length", &length, 0.0, 0.0, "%.2f s", ImGuiInputTextFlags_EnterReturnsTrue) &&
      std::isfinite(length))
    t.clip.length = std::clamp(length, 0.0, kMaxKeyTime);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(60.0f);
  if (ImGui::InputDouble("fps", &fps, 0.0, 0.0, "%.4g", ImGuiInputTextFlags_EnterReturnsTrue) && std::isfinite(fps))
    t.clip.fps = std::clamp(fps, 1.0, kMaxFps);
  ImGui::SameLine();
  if (bool loop = t.clip.loop; ImGui::Checkbox("Loop##keys", &loop)) set_loop(state, loop);
  ImGui::SameLine();
  ImGui::BeginDisabled(!has_clip(state));
  ImGui::SetNextItemWidth(60.0f);
  ImGui::InputDouble("##clipfps", &t.clip_to_keys_fps, 0.0, 0.0, "%.3g /s");
  t.clip_to_keys_fps = std::isfinite(t.clip_to_keys_fps) ? std::clamp(t.clip_to_keys_fps, 0.1, 240.0) : 10.0;
  ImGui::SameLine();
  if (ImGui::Button("Clip to keys")) clip_to_keys(state);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(t.clip.keys.empty());
  if (ImGui::Button("Clear keys")) {
    t.clip.keys.clear();
    t.selected = -1;
    report(t, "keys cleared: the clip plays again", false);
  }
  ImGui::EndDisabled();
}

void project_controls(AppState& state) {
  Timeline& t = state.timeline;
  ImGui::SetNextItemWidth(std::max(120.0f, ImGui::GetContentRegionAvail().x - 110.0f));
  ImGui::InputText("##project", &t.project_path);
  ImGui::SameLine();
  if (ImGui::Button("Save")) save_project(state);
  ImGui::SameLine();
  if (ImGui::Button("Load")) load_project(state);
  if (!t.message.empty()) {
    if (t.message_is_error)
      ImGui::TextColored(ImVec4(1.0f, 0.42f, 0.36f, 1.0f), "%s", t.message.c_str());
    else
      ImGui::TextDisabled("%s", t.message.c_str());
  }
}

}  // namespace

bool keys_drive_pose(const AppState& state) { return !state.timeline.clip.keys.empty(); }

double playback_duration(const AppState& state) {
  if (keys_drive_pose(state)) return state.timeline.clip.duration();
  if (retarget_playing(state)) return retarget_duration(state);
  return state.character ? state.character->clip_duration(state.playback.clip) : 0.0;
}

void key_current_pose(AppState& state) {
  if (!state.character) return;
  Timeline& t = state.timeline;
  PoseKey key;
  key.time = std::max(0.0, state.playback.time);
  key.pose = state.character->pose();
  key.pose.scales.clear();
  if (static_cast<int>(key.pose.rotations.size()) != state.character->skeleton().joint_count()) return;
  t.clip.length = std::max(t.clip.length, key.time);
  t.selected = set_key(t.clip, std::move(key));
  state.overrides.clear();
  if (t.clip.keys.size() == 1) t.clip.loop = state.playback.loop;  // the first key keeps the playback's looping
  report(t,
         fmt::format("keyed at {:.3f} s ({} keys)", t.clip.keys[static_cast<std::size_t>(t.selected)].time,
                     t.clip.keys.size()),
         false);
}

void delete_selected_key(AppState& state) {
  Timeline& t = state.timeline;
  if (t.selected < 0 || t.selected >= static_cast<int>(t.clip.keys.size())) return;
  t.clip.keys.erase(t.clip.keys.begin() + t.selected);
  t.selected = std::min(t.selected, static_cast<int>(t.clip.keys.size()) - 1);
  t.dragging = false;
}

void duplicate_selected_key(AppState& state) {
  Timeline& t = state.timeline;
  if (t.selected < 0 || t.selected >= static_cast<int>(t.clip.keys.size())) return;
  PoseKey copy = t.clip.keys[static_cast<std::size_t>(t.selected)];
  copy.time = std::abs(state.playback.time - copy.time) < 1e-6 ? copy.time + 1.0 : std::max(0.0, state.playback.time);
  t.clip.length = std::max(t.clip.length, copy.time);
  state.playback.time = copy.time;
  t.selected = set_key(t.clip, std::move(copy));
}

void jump_to_key(AppState& state, int direction) {
  Timeline& t = state.timeline;
  const double now = state.playback.time;
  int best = -1;
  for (int k = 0; k < static_cast<int>(t.clip.keys.size()); ++k) {
    const double time = t.clip.keys[static_cast<std::size_t>(k)].time;
    if (direction > 0 ? time > now + 1e-6 : time < now - 1e-6) {
      if (best < 0 || (direction > 0) == (time < t.clip.keys[static_cast<std::size_t>(best)].time)) best = k;
    }
  }
  if (best < 0) return;
  t.selected = best;
  state.playback.time = t.clip.keys[static_cast<std::size_t>(best)].time;
  state.playback.animate = false;
}

void clip_to_keys(AppState& state) {
  Timeline& t = state.timeline;
  if (!state.character || !has_clip(state)) return;
  const Character& c = state.character->character();
  const Clip& clip = c.clips[static_cast<std::size_t>(state.playback.clip)];
  try {
    const double fps = t.clip.fps;
    t.clip = keys_from_clip(c.skeleton, clip, t.clip_to_keys_fps, state.playback.loop);
    t.clip.fps = fps;
    t.selected = -1;
    report(t, fmt::format("{} keys from clip \"{}\"", t.clip.keys.size(), clip.name()), false);
  } catch (const std::invalid_argument& e) {  // a clip too long for keys at that rate
    report(t, e.what(), true);
  }
}

void save_project(AppState& state) {
  Timeline& t = state.timeline;
  if (!state.character) return;
  if (t.project_path.empty()) return report(t, "give the project a path to save to", true);
  try {
    write_project(t.project_path, t.character_spec, state.character->skeleton(), t.clip);
    report(t, fmt::format("saved {} keys to {}", t.clip.keys.size(), t.project_path), false);
  } catch (const std::exception& e) {
    report(t, e.what(), true);
  }
}

void load_project(AppState& state) {
  Timeline& t = state.timeline;
  if (t.project_path.empty()) return report(t, "give the path of a project to load", true);
  state.open_request = t.project_path;
}

void timeline_on_character_changed(AppState& state, const std::string& spec, std::optional<ProjectKeys> project) {
  Timeline& t = state.timeline;
  t.clip = RawPoseKeys{};
  t.selected = -1;
  t.dragging = false;
  t.character_spec = spec;
  report(t, "", false);
  const Character& c = state.character->character();
  t.clip.length = c.clips.empty() || c.clips[0].duration() <= 0.0 ? kDefaultLength : c.clips[0].duration();
  if (!c.clips.empty())
    if (const ChannelClip* channels = c.clips[0].channels(); channels != nullptr && channels->frame_time > 0.0)
      t.clip.fps = std::min(1.0 / channels->frame_time, kMaxFps);
  if (project) {
    t.clip = std::move(project->clip);
    t.character_spec = std::move(project->character_spec);
    t.project_path = spec;
    set_loop(state, t.clip.loop);
    report(t, fmt::format("{} keys from {}", t.clip.keys.size(), spec), false);
    return;
  }
  const std::filesystem::path path(spec);
  t.project_path =
      spec == kBuiltinSpec ? "builtin.keys.json" : std::filesystem::path(path).replace_extension(".keys.json").string();
}

bool timeline_on_key(AppState& state, int key) {
  switch (key) {
    case GLFW_KEY_K: key_current_pose(state); return true;
    case GLFW_KEY_DELETE: delete_selected_key(state); return true;
    case GLFW_KEY_D: duplicate_selected_key(state); return true;
    case GLFW_KEY_COMMA: jump_to_key(state, -1); return true;
    case GLFW_KEY_PERIOD: jump_to_key(state, +1); return true;
    default: return false;
  }
}

void draw_timeline(AppState& state) {
  if (!state.character || state.scene.width < 200) return;
  Timeline& t = state.timeline;
  // One looping switch while the keys drive: the Playback panel's Loop and the timeline's are the same.
  if (keys_drive_pose(state)) t.clip.loop = state.playback.loop;
  const float width = static_cast<float>(state.scene.width) - 16.0f;
  // Along the bottom of the window; the scene is drawn above it (strip_height).
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(state.scene.x) + 8.0f, ImGui::GetIO().DisplaySize.y - 8.0f),
                          ImGuiCond_Always, ImVec2(0.0f, 1.0f));
  ImGui::SetNextWindowSizeConstraints(ImVec2(width, 0.0f), ImVec2(width, FLT_MAX));
  ImGui::SetNextWindowBgAlpha(0.75f);
  if (!ImGui::Begin("Timeline", nullptr,
                    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_AlwaysAutoResize |
                        ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing)) {
    t.strip_height = static_cast<int>(ImGui::GetWindowHeight()) + 16;  // collapsed: the title bar
    ImGui::End();
    return;
  }
  if (ImGui::Button("Key (K)")) key_current_pose(state);
  ImGui::SameLine();
  const bool has_selection = t.selected >= 0 && t.selected < static_cast<int>(t.clip.keys.size());
  ImGui::BeginDisabled(!has_selection);
  if (ImGui::Button("Delete (Del)")) delete_selected_key(state);
  ImGui::SameLine();
  if (ImGui::Button("Duplicate (D)")) duplicate_selected_key(state);
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button(state.playback.animate ? "Pause" : "Play")) toggle_playback(state);
  ImGui::SameLine();
  ImGui::TextDisabled("%.3f s   %s", state.playback.time,
                      keys_drive_pose(state) ? fmt::format("{} keys drive the pose", t.clip.keys.size()).c_str()
                                             : "no keys: the clip plays");
  draw_strip(state, std::max(t.clip.duration(), 0.1));
  selected_key_controls(state);
  clip_controls(state);
  project_controls(state);
  t.strip_height = static_cast<int>(ImGui::GetWindowHeight()) + 16;
  ImGui::End();
}

}  // namespace marionette::app
