#include "app/gui.hpp"

#include <filesystem>

#include <fmt/format.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/controls.hpp"
#include "app/files.hpp"
#include "app/play_mode.hpp"
#include "app/capture_panel.hpp"
#include "app/retarget_panel.hpp"

namespace marionette::app {
namespace {

const ImVec4 kErrorColour(1.0f, 0.42f, 0.36f, 1.0f);
const ImVec4 kDimColour(0.65f, 0.65f, 0.65f, 1.0f);

std::string speed_label(int exponent) {
  return exponent < 0 ? fmt::format("1/{}x", 1 << -exponent) : fmt::format("{}x", 1 << exponent);
}

std::string axis_names(EulerOrder order) {
  std::string out;
  for (Axis a : order.axes) out += static_cast<char>('X' + static_cast<int>(a));
  return out;
}

void file_section(AppState& state) {
  ImGui::SetNextItemWidth(-60.0f);
  const bool entered = ImGui::InputText("##path", &state.path_field, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if ((ImGui::Button("Open") || entered) && !state.path_field.empty()) state.open_request = state.path_field;
  if (ImGui::Button("Browse...")) state.show_browser = true;
  ImGui::SameLine();
  if (ImGui::Button("Built-in")) state.open_request = "builtin:";
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1.0f);
  if (ImGui::BeginCombo("##recent", "Recent", ImGuiComboFlags_HeightLarge)) {
    if (state.recent.empty()) ImGui::TextColored(kDimColour, "nothing opened yet");
    for (const std::string& file : state.recent)
      if (ImGui::Selectable(file.c_str())) state.open_request = file;
    ImGui::EndCombo();
  }
  if (!state.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kErrorColour);
    ImGui::TextWrapped("%s", state.error.c_str());
    ImGui::PopStyleColor();
    if (ImGui::SmallButton("Dismiss")) state.error.clear();
  }
  if (!state.character) return;
  const Character& c = state.character->character();
  ImGui::TextWrapped("%s", c.source.c_str());
  ImGui::TextColored(kDimColour, "%d joints, %zu meshes, %zu vertices, %zu clips", c.skeleton.joint_count(),
                     c.meshes.size(), state.character->vertex_count(), c.clips.size());
}

void view_section(AppState& state, const GuiContext& context) {
  for (int v = 0; v < kViewCount; ++v) {
    const View view = static_cast<View>(v);
    if (v % 3 != 0) ImGui::SameLine();
    if (ImGui::RadioButton(fmt::format("{} {}", v + 1, view_name(view)).c_str(), state.draw.view == view))
      state.draw.view = view;
  }
  const bool has_skin = state.character && !state.character->meshes().empty();
  if (!has_skin) ImGui::TextColored(kDimColour, "no skin in this file: the skin views show the skeleton");
  ImGui::BeginDisabled(!is_skin_view(state.draw.view) || !has_skin);
  constexpr const char* kShadings[] = {"Light", "Weights", "Difference"};
  for (int s = 0; s < 3; ++s) {
    if (s > 0) ImGui::SameLine();
    if (ImGui::RadioButton(kShadings[s], static_cast<int>(state.draw.shading) == s))
      state.draw.shading = static_cast<Shading>(s);
  }
  if (state.draw.shading == Shading::Difference)
    ImGui::TextColored(kDimColour, "|LBS - DQS|: blue 0 to red %.3g (file units)", context.difference_range);
  ImGui::Checkbox("Skeleton over skin", &state.draw.skeleton_over_skin);
  ImGui::SameLine();
  ImGui::Checkbox("Bind pose", &state.bind_pose);
  ImGui::Checkbox("Back faces", &state.draw.back_faces);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::Checkbox("MSAA 4x", &state.antialias);
  ImGui::Checkbox("Joint axes", &state.draw.joint_axes);
  ImGui::SameLine();
  ImGui::Checkbox("Grid", &state.draw.grid);
  ImGui::Checkbox("Camera follows the root", &state.follow);
  ImGui::SameLine();
  if (ImGui::Button("Frame (F)")) state.frame_camera = true;
}

void playback_section(AppState& state) {
  const Character& c = state.character->character();
  if (c.clips.empty() && !retarget_playing(state)) {
    ImGui::TextColored(kDimColour, "no clips: the rest pose");
    return;
  }
  Playback& p = state.playback;
  if (bool animate = p.animate; ImGui::Checkbox("Animate", &animate)) toggle_playback(state);
  ImGui::SameLine();
  ImGui::Checkbox("Loop", &p.loop);
  const double duration = playback_duration(state);
  const double zero = 0.0;
  ImGui::SetNextItemWidth(-50.0f);
  ImGui::SliderScalar("Time", ImGuiDataType_Double, &p.time, &zero, &duration, "%.3f s");
  if (const ChannelClip* channels = retarget_playing(state) ? nullptr : c.clips[p.clip].channels())
    ImGui::TextColored(kDimColour, "frame %.2f of %d, %.4g fps", p.time / channels->frame_time, channels->frame_count,
                       1.0 / channels->frame_time);
  ImGui::SetNextItemWidth(-50.0f);
  ImGui::SliderInt("Speed", &p.speed_exponent, -4, 4, speed_label(p.speed_exponent).c_str());
  if (c.clips.size() > 1 && ImGui::BeginListBox("##clips", ImVec2(-1.0f, 5 * ImGui::GetTextLineHeightWithSpacing()))) {
    for (int i = 0; i < static_cast<int>(c.clips.size()); ++i) {
      const std::string label = fmt::format("{}  ({:.2f} s)##{}", c.clips[i].name(), c.clips[i].duration(), i);
      if (ImGui::Selectable(label.c_str(), i == p.clip)) {
        p.clip = i;
        p.time = 0.0;
      }
    }
    ImGui::EndListBox();
  }
}

void joint_section(AppState& state) {
  const Skeleton& s = state.character->skeleton();
  if (s.joint_count() == 0) return;
  const int selected = state.selected_joint;
  ImGui::SetNextItemWidth(-1.0f);
  if (ImGui::BeginCombo("##joint", s.joint(selected).name.c_str(), ImGuiComboFlags_HeightLarge)) {
    for (int j = 0; j < s.joint_count(); ++j) {
      const std::string label = fmt::format("{}{}##{}", s.joint(j).name, state.overrides.contains(j) ? "  *" : "", j);
      if (ImGui::Selectable(label.c_str(), j == selected)) select_joint(state, j);
    }
    ImGui::EndCombo();
  }
  const EulerOrder order = editing_order(state.character->character().layout(), selected);
  Eigen::Vector3d angles = joint_angles(state);
  bool changed = false;
  for (int a = 0; a < 3; ++a) {
    const double lo = -180.0, hi = 180.0;
    const std::string label = fmt::format("{}##angle{}", static_cast<char>('X' + static_cast<int>(order.axes[a])), a);
    ImGui::SetNextItemWidth(-30.0f);
    changed |= ImGui::SliderScalar(label.c_str(), ImGuiDataType_Double, &angles[a], &lo, &hi, "%.1f deg");
  }
  if (changed) set_joint_angles(state, angles);
  const bool edited = state.overrides.contains(selected);
  ImGui::TextColored(kDimColour, "%s order, %s", axis_names(order).c_str(),
                     edited ? "edited: holds over the clip" : "from the clip");
  ImGui::BeginDisabled(!edited);
  if (ImGui::Button("Reset (R)")) reset_joint(state);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(state.overrides.empty());
  if (ImGui::Button("Reset all")) state.overrides.clear();
  ImGui::EndDisabled();
  if (state.draw.shading == Shading::Weights && is_skin_view(state.draw.view)) {
    ImGui::SameLine();
    const Eigen::Vector3f c = joint_colour(selected);
    ImGui::ColorButton("its weight colour", ImVec4(c.x(), c.y(), c.z(), 1.0f));
  }
}

void main_panel(AppState& state, const GuiContext& context) {
  // The app clears the panel's column in the window colour, so the panel draws no background (on llvmpipe
  // every pixel the GUI blends costs).
  const float width = static_cast<float>(kPanelWidth);
  ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(width, static_cast<float>(context.height)), ImGuiCond_Always);
  ImGui::Begin("Marionette", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoBackground |
                   ImGuiWindowFlags_NoSavedSettings);
  if (ImGui::CollapsingHeader("File", ImGuiTreeNodeFlags_DefaultOpen)) file_section(state);
  if (ImGui::CollapsingHeader("Play (6)", state.play.database ? ImGuiTreeNodeFlags_DefaultOpen : 0))
    play_section(state);
  if (state.character) {
    if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) view_section(state, context);
    if (ImGui::CollapsingHeader("Playback", ImGuiTreeNodeFlags_DefaultOpen)) playback_section(state);
    if (ImGui::CollapsingHeader("Joint", ImGuiTreeNodeFlags_DefaultOpen)) joint_section(state);
    if (ImGui::CollapsingHeader("Inverse kinematics")) ik_section(state);
    if (ImGui::CollapsingHeader("Retarget", state.retarget.source ? ImGuiTreeNodeFlags_DefaultOpen : 0))
      retarget_section(state);
    if (ImGui::CollapsingHeader("Capture", state.capture.video ? ImGuiTreeNodeFlags_DefaultOpen : 0))
      capture_section(state);
  }
  ImGui::Separator();
  if (ImGui::Button(state.show_help ? "Hide help (H)" : "Help (H)")) state.show_help = !state.show_help;
  ImGui::SameLine();
  ImGui::TextColored(kDimColour, "Tab hides the panels");
  ImGui::End();
}

void overlay(const char* name, ImVec2 position, ImVec2 pivot) {
  ImGui::SetNextWindowPos(position, ImGuiCond_Always, pivot);
  ImGui::SetNextWindowBgAlpha(0.55f);
  ImGui::Begin(name, nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs);
}

void stats_overlay(const AppState& state, const GuiContext& context) {
  overlay("##stats", ImVec2(static_cast<float>(context.width) - 8.0f, 8.0f), ImVec2(1.0f, 0.0f));
  const Timings& t = state.timings;
  ImGui::Text("%.0f fps   frame %.2f ms", t.frame > 0.0 ? 1000.0 / t.frame : 0.0, t.frame);
  if (is_skin_view(state.draw.view) && !is_gpu_view(state.draw.view))
    ImGui::Text("CPU skinning %.3f ms", t.cpu_skinning);
  else
    ImGui::TextColored(kDimColour, "CPU skinning off (GPU or skeleton view)");
  ImGui::Text("GPU %.2f ms (scene)", t.gpu);
  if (state.character)
    ImGui::Text("%zu vertices, %d joints", state.character->vertex_count(), state.character->skeleton().joint_count());
  ImGui::TextColored(kDimColour, "%s", context.renderer.c_str());
  ImGui::End();
}

void status_bar(const AppState& state) {
  if (!state.character || state.character->skeleton().joint_count() == 0 || state.play.active) return;
  overlay(
      "##status",
      ImVec2(static_cast<float>(state.scene.x) + 8.0f, static_cast<float>(state.scene.y + state.scene.height) - 8.0f),
      ImVec2(0.0f, 1.0f));
  const int j = state.selected_joint;
  const Skeleton& s = state.character->skeleton();
  const Eigen::Vector3d a = joint_angles(state);
  const Eigen::Vector3d p = state.character->model()[j].translation();
  ImGui::Text("%s   %s (%.1f, %.1f, %.1f) deg   position (%.4g, %.4g, %.4g)%s   %s", s.joint(j).name.c_str(),
              axis_names(editing_order(state.character->character().layout(), j)).c_str(), a.x(), a.y(), a.z(), p.x(),
              p.y(), p.z(), state.overrides.contains(j) ? "   edited" : "",
              std::string(view_name(state.draw.view)).c_str());
  ImGui::End();
}

void help_window(AppState& state) {
  ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::Begin("Help", &state.show_help, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings);
  if (ImGui::BeginTable("controls", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    for (const Control& c : controls()) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(c.keys.data(), c.keys.data() + c.keys.size());
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(c.action.data(), c.action.data() + c.action.size());
    }
    ImGui::EndTable();
  }
  ImGui::Separator();
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 34.0f);
  ImGui::TextUnformatted(
      "Posing: an edited joint is an override on top of the clip. It replaces that joint's sampled rotation "
      "with the Euler angles you give it (in the joint's own channel order), and holds them while the other "
      "joints play; R or Reset gives the joint back to the clip. Right-dragging a joint solves inverse "
      "kinematics every frame: its ancestors (Chain) turn so it follows the cursor, pinned joints (P) hold "
      "still, and the solved angles become overrides like any other. Keys (K, the timeline strip) hold the "
      "whole pose on screen; while a character has keys they drive its pose and override its clip (Clear "
      "keys gives the clip back; Clip to keys turns the clip into keys), edited joints hold on top until "
      "keyed. The skin views skin the pose on the CPU "
      "(2, 4) or in the vertex shader (3, 5); Difference colours |LBS - DQS| per vertex.");
  ImGui::PopTextWrapPos();
  ImGui::End();
}

void browser_window(AppState& state) {
  if (state.browser_folder.empty()) state.browser_folder = std::filesystem::current_path();
  if (state.browser_listed != state.browser_folder) {
    state.browser_entries = list_folder(state.browser_folder);
    state.browser_listed = state.browser_folder;
  }
  ImGui::SetNextWindowSize(ImVec2(460.0f, 420.0f), ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::Begin("Open a file", &state.show_browser, ImGuiWindowFlags_NoSavedSettings);
  ImGui::TextWrapped("%s", state.browser_folder.string().c_str());
  if (ImGui::Button("Up")) state.browser_folder = state.browser_folder.parent_path();
  ImGui::BeginChild("entries");
  for (const FolderEntry& e : state.browser_entries) {
    const std::string label = e.is_folder ? e.name + "/" : e.name;
    if (!ImGui::Selectable(label.c_str())) continue;
    const std::filesystem::path path = state.browser_folder / e.name;
    if (e.is_folder) {
      state.browser_folder = path;
    } else {
      state.open_request = path.string();
      state.show_browser = false;
    }
  }
  ImGui::EndChild();
  ImGui::End();
}

}  // namespace

void draw_gui(AppState& state, const GuiContext& context) {
  draw_ik_overlay(state);
  draw_timeline(state);
  if (!state.show_gui) return;
  main_panel(state, context);
  stats_overlay(state, context);
  status_bar(state);
  capture_video_window(state);
  if (state.show_help) help_window(state);
  if (state.show_browser) browser_window(state);
}

}  // namespace marionette::app
