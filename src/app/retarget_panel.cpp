#include "app/retarget_panel.hpp"

#include <filesystem>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/state.hpp"
#include "app/timeline.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/project/document.hpp"

namespace marionette::app {
namespace {

using R = HumanoidRole;

const ImVec4 kErrorColour(1.0f, 0.42f, 0.36f, 1.0f);
const ImVec4 kDimColour(0.65f, 0.65f, 0.65f, 1.0f);

// A character's side: the map found on its reference, or its preset where one is saved beside it (a preset
// that cannot be read leaves the map found, and says why in `message`).
RetargetSide make_side(const Character& c, const Clip* clip, std::string& message) {
  RetargetSide side{find_humanoid_reference(c.skeleton, clip, std::nullopt), {}, ""};
  side.map = side.reference.detection.map;
  const std::filesystem::path preset = humanoid_map_path(c.source);
  std::error_code missing;
  if (!std::filesystem::exists(preset, missing)) return side;
  try {
    side.map = read_humanoid_map(c.skeleton, preset);
    side.preset = preset.string();
  } catch (const InputError& e) {
    message = e.what();
  }
  return side;
}

const Clip* first_clip(const Character& c) { return c.clips.empty() ? nullptr : &c.clips.front(); }

// The rig and the player again, after any change of the pair, a map or the options.
void rebuild(AppState& state) {
  RetargetPanel& r = state.retarget;
  r.player.reset();
  r.rig.reset();
  if (!r.source || !r.from || !r.to || !state.character) return;
  const Character& target = state.character->character();
  for (const auto& [side, name] : {std::pair{&*r.from, r.source->source}, std::pair{&*r.to, target.source}}) {
    std::vector<std::string_view> missing;
    for (R role : side->map.missing_core_roles()) missing.push_back(humanoid_role_name(role));
    if (!missing.empty()) {
      r.error = fmt::format("{}: expected a humanoid skeleton, found no {} (pick their joints below)", name,
                            fmt::join(missing, ", "));
      return;
    }
  }
  const Clip& clip = r.source->clips[static_cast<std::size_t>(r.clip)];
  const double fps = clip.channels() ? 1.0 / clip.channels()->frame_time : RetargetClipOptions{}.fps;
  try {
    r.rig.emplace(build_retarget_rig({&r.source->skeleton, &r.from->map, &r.from->reference.pose, r.source->layout()},
                                     {&target.skeleton, &r.to->map, &r.to->reference.pose, target.layout()}));
    r.player.emplace(*r.rig, clip, RetargetClipOptions{fps, r.plant_feet, r.hand_goals});
    r.error.clear();
  } catch (const std::exception& e) {
    r.player.reset();
    r.rig.reset();
    r.error = e.what();
  }
}

RetargetSide* shown_side(RetargetPanel& r) {
  std::optional<RetargetSide>& side = r.show_source_map ? r.from : r.to;
  return side ? &*side : nullptr;
}

const Character* side_character(const AppState& state) {
  return state.retarget.show_source_map ? state.retarget.source.get()
                                        : (state.character ? &state.character->character() : nullptr);
}

// The role's joints as the combo shows them.
std::string role_label(const Skeleton& s, const HumanoidMap& map, R role) {
  if (!map.has(role)) return "(none)";
  std::vector<std::string_view> names;
  for (int j : map.chain(role)) names.push_back(s.joint(j).name);
  return fmt::format("{}", fmt::join(names, ", "));
}

}  // namespace

void retarget_on_character_changed(AppState& state) {
  RetargetPanel& r = state.retarget;
  r.to.reset();
  if (!state.character) return;
  const Character& c = state.character->character();
  r.to = make_side(c, first_clip(c), r.message);
  rebuild(state);
}

void open_retarget_clip(AppState& state, const std::string& file) {
  RetargetPanel& r = state.retarget;
  close_retarget_clip(state);
  r.path_field = file;
  try {
    auto source = std::make_unique<Character>(open_document(file).character);
    for (const std::string& w : source->warnings) fmt::print(stderr, "{}\n", w);
    if (source->clips.empty()) throw InputError(fmt::format("{}: expected a file with clips, found none", file));
    r.from = make_side(*source, first_clip(*source), r.message);
    r.source = std::move(source);
  } catch (const std::exception& e) {
    r.error = e.what();
    fmt::print(stderr, "marionette: {}\n", e.what());
    return;
  }
  state.playback.time = 0.0;
  rebuild(state);
  if (r.player) fmt::print(stderr, "marionette: retargeting {} onto {}\n", file, state.character->character().source);
}

void close_retarget_clip(AppState& state) {
  RetargetPanel& r = state.retarget;
  r.player.reset();
  r.rig.reset();
  r.from.reset();
  r.source.reset();
  r.clip = 0;
  r.show_source_map = false;
  r.error.clear();
  r.message.clear();
}

void set_retarget_role(AppState& state, HumanoidRole role, int joint) {
  RetargetPanel& r = state.retarget;
  RetargetSide* side = shown_side(r);
  const Character* c = side_character(state);
  if (side == nullptr || c == nullptr || joint >= c->skeleton.joint_count()) return;
  HumanoidMap map = side->map;
  std::vector<int>& chain = map.roles[static_cast<int>(role)];
  chain.clear();
  if (joint >= 0 && is_chain_role(role)) {
    // Up from `joint` to the role before the chain; a joint not below it is a chain of its own.
    const int before = role == R::Spine ? map.joint(R::Hips) : map.joint(R::Spine);
    int j = joint;
    for (; j >= 0 && j != before; j = c->skeleton.joint(j).parent) chain.insert(chain.begin(), j);
    if (j < 0 || before < 0) chain = {joint};
  } else if (joint >= 0) {
    chain = {joint};
  }
  if (const std::string problem = validate_humanoid_map(c->skeleton, map); !problem.empty()) {
    r.error = fmt::format("{}: {}", humanoid_role_name(role), problem);
    return;
  }
  side->map = std::move(map);
  r.error.clear();
  r.message = "edited: Save map keeps it";
  rebuild(state);
}

void save_retarget_map(AppState& state) {
  RetargetPanel& r = state.retarget;
  RetargetSide* side = shown_side(r);
  const Character* c = side_character(state);
  if (side == nullptr || c == nullptr) return;
  const std::filesystem::path path = humanoid_map_path(c->source);
  try {
    std::error_code error;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), error);
    write_humanoid_map(path, c->skeleton, side->map);
    side->preset = path.string();
    r.message = fmt::format("saved {}", path.string());
  } catch (const std::exception& e) {
    r.message = e.what();
  }
}

bool retarget_playing(const AppState& state) { return state.retarget.player.has_value(); }

double retarget_duration(const AppState& state) {
  const RetargetPanel& r = state.retarget;
  return r.player ? r.source->clips[static_cast<std::size_t>(r.clip)].duration() : 0.0;
}

const Pose* retarget_pose(AppState& state) {
  RetargetPanel& r = state.retarget;
  if (!r.player || keys_drive_pose(state)) return nullptr;
  r.player->sample(state.playback.time, r.pose);
  return &r.pose;
}

std::optional<Eigen::Vector3d> retarget_world_hips(const AppState& state) {
  const RetargetPanel& r = state.retarget;
  if (!r.rig || !state.character || keys_drive_pose(state)) return std::nullopt;
  return state.character->normalization() * state.character->model()[r.rig->target_hips].translation();
}

void retarget_section(AppState& state) {
  RetargetPanel& r = state.retarget;
  ImGui::SetNextItemWidth(-60.0f);
  const bool entered = ImGui::InputText("##clipfile", &r.path_field, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if ((ImGui::Button("Open##clipfile") || entered) && !r.path_field.empty()) open_retarget_clip(state, r.path_field);
  if (!r.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kErrorColour);
    ImGui::TextWrapped("%s", r.error.c_str());
    ImGui::PopStyleColor();
  }
  if (!r.source) {
    ImGui::TextColored(kDimColour, "a clip file to play on this character through the humanoid maps");
    return;
  }
  ImGui::TextWrapped("%s", r.source->source.c_str());
  if (r.source->clips.size() > 1) {
    ImGui::SetNextItemWidth(-60.0f);
    if (ImGui::BeginCombo("Clip##retarget", r.source->clips[static_cast<std::size_t>(r.clip)].name().c_str())) {
      for (int i = 0; i < static_cast<int>(r.source->clips.size()); ++i)
        if (ImGui::Selectable(fmt::format("{}##{}", r.source->clips[i].name(), i).c_str(), i == r.clip)) {
          r.clip = i;
          rebuild(state);
        }
      ImGui::EndCombo();
    }
  }
  bool changed = ImGui::Checkbox("Plant feet", &r.plant_feet);
  ImGui::SameLine();
  changed |= ImGui::Checkbox("Hand goals", &r.hand_goals);
  if (changed) rebuild(state);
  ImGui::SameLine();
  if (ImGui::Button("Close##clipfile")) return close_retarget_clip(state);
  if (r.rig)
    ImGui::TextColored(kDimColour, "playing on %s, legs x%.3g", state.character->character().source.c_str(),
                       r.rig->leg_ratio);

  if (ImGui::RadioButton("Character's map", !r.show_source_map)) r.show_source_map = false;
  ImGui::SameLine();
  if (ImGui::RadioButton("Clip file's map", r.show_source_map)) r.show_source_map = true;
  const RetargetSide* side = shown_side(r);
  const Character* c = side_character(state);
  if (side == nullptr || c == nullptr) return;
  for (int i = 0; i < kHumanoidRoleCount; ++i) {
    const R role = static_cast<R>(i);
    ImGui::TextUnformatted(humanoid_role_name(role).data(),
                           humanoid_role_name(role).data() + humanoid_role_name(role).size());
    ImGui::SameLine(130.0f);
    ImGui::SetNextItemWidth(-1.0f);
    if (!ImGui::BeginCombo(fmt::format("##role{}", i).c_str(), role_label(c->skeleton, side->map, role).c_str(),
                           ImGuiComboFlags_HeightLarge))
      continue;
    if (ImGui::Selectable("(none)", !side->map.has(role))) set_retarget_role(state, role, -1);
    for (int j = 0; j < c->skeleton.joint_count(); ++j)
      if (ImGui::Selectable(fmt::format("{}##{}", c->skeleton.joint(j).name, j).c_str(), side->map.joint(role) == j))
        set_retarget_role(state, role, j);
    ImGui::EndCombo();
  }
  if (ImGui::Button("Save map")) save_retarget_map(state);
  ImGui::SameLine();
  ImGui::TextColored(kDimColour, "%s", side->preset.empty() ? "found, not saved" : side->preset.c_str());
  if (!r.message.empty()) ImGui::TextWrapped("%s", r.message.c_str());
}

}  // namespace marionette::app
