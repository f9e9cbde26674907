#include "app/ik_tool.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/state.hpp"
#include "marionette/io/joint_limits_file.hpp"
#include "marionette/io/pose_prior_file.hpp"

namespace marionette::app {
namespace {

constexpr double kPickReach = 12.0;  // pixels from a joint that still pick it
constexpr double kDepthTie = 4.0;    // pixels within which the joint nearer the camera wins

const ImU32 kPinColour = IM_COL32(255, 140, 40, 255);
const ImU32 kHoverColour = IM_COL32(255, 235, 80, 255);
const ImU32 kTargetColour = IM_COL32(90, 220, 255, 255);

bool has_joints(const AppState& state) {
  return state.character && state.character->skeleton().joint_count() > 0 && state.scene.width > 0 &&
         state.scene.height > 0;
}

// Model space to clip space for the scene's camera.
Eigen::Matrix4d model_to_clip(const AppState& state) {
  return state.camera.view_projection(state.scene.aspect()).cast<double>() *
         Eigen::Affine3d(state.character->normalization()).matrix();
}

Eigen::Matrix4d world_to_clip(const AppState& state) {
  return state.camera.view_projection(state.scene.aspect()).cast<double>();
}

// A world point in window coordinates, and its distance along the view (clip w); w <= 0 is behind the camera.
struct ScreenPoint {
  double x = 0.0, y = 0.0, w = 0.0;
};
ScreenPoint to_screen(const AppState& state, const Eigen::Matrix4d& to_clip, const Eigen::Vector3d& p) {
  const Eigen::Vector4d clip = to_clip * p.homogeneous();
  const Viewport& v = state.scene;
  if (clip.w() <= 0.0) return {0.0, 0.0, clip.w()};
  return {v.x + (clip.x() / clip.w() + 1.0) / 2.0 * v.width, v.y + (1.0 - clip.y() / clip.w()) / 2.0 * v.height,
          clip.w()};
}

Eigen::Vector3d world_position(const AppState& state, int joint) {
  return state.character->normalization() * state.character->model()[static_cast<std::size_t>(joint)].translation();
}

Eigen::Vector3d view_direction(const AppState& state) {
  return (state.camera.target - state.camera.eye()).cast<double>().normalized();
}

// The ray from the eye through window point (x, y), in the world.
bool window_ray(const AppState& state, double x, double y, Eigen::Vector3d& origin, Eigen::Vector3d& direction) {
  const Viewport& v = state.scene;
  const double nx = 2.0 * (x - v.x) / v.width - 1.0, ny = 1.0 - 2.0 * (y - v.y) / v.height;
  const Eigen::Matrix4d inverse = world_to_clip(state).inverse();
  const Eigen::Vector4d near_point = inverse * Eigen::Vector4d(nx, ny, -1.0, 1.0);
  const Eigen::Vector4d far_point = inverse * Eigen::Vector4d(nx, ny, 1.0, 1.0);
  if (near_point.w() == 0.0 || far_point.w() == 0.0) return false;
  origin = near_point.head<3>() / near_point.w();
  direction = far_point.head<3>() / far_point.w() - origin;
  const double length = direction.norm();
  if (!(length > 0.0) || !std::isfinite(length)) return false;
  direction /= length;
  return origin.allFinite();
}

bool is_pinned(const IkTool& ik, int joint) { return std::binary_search(ik.pins.begin(), ik.pins.end(), joint); }

}  // namespace

int pick_joint_in_depth(const AppState& state, double x, double y) {
  if (!has_joints(state)) return -1;
  const Eigen::Matrix4d to_clip = model_to_clip(state);
  const std::span<const Transform> model = state.character->model();
  std::vector<std::pair<double, ScreenPoint>> near;  // distance on screen, the joint's point
  std::vector<int> joints;
  double best = kPickReach;
  for (int j = 0; j < static_cast<int>(model.size()); ++j) {
    const ScreenPoint p = to_screen(state, to_clip, model[static_cast<std::size_t>(j)].translation());
    if (p.w <= 0.0) continue;
    const double d = std::hypot(p.x - x, p.y - y);
    if (d > kPickReach) continue;
    best = std::min(best, d);
    near.emplace_back(d, p);
    joints.push_back(j);
  }
  // Joints that overlap on screen (a hand in front of a hip): the one nearest the camera.
  int picked = -1;
  double nearest_depth = 0.0;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (near[i].first > best + kDepthTie) continue;
    if (picked < 0 || near[i].second.w < nearest_depth) {
      picked = joints[i];
      nearest_depth = near[i].second.w;
    }
  }
  return picked;
}

bool ik_begin_drag(AppState& state, double x, double y) {
  IkTool& ik = state.ik;
  if (!ik.enabled || !has_joints(state) || state.bind_pose) return false;
  const int joint = pick_joint_in_depth(state, x, y);
  if (joint < 0) return false;
  ik.dragged = joint;
  ik.hovered = joint;
  state.selected_joint = joint;
  ik.target = world_position(state, joint);
  ik.cursor_y = y;
  ik.pin_targets.clear();
  for (int pin : ik.pins) ik.pin_targets.push_back(world_position(state, pin));
  return true;
}

bool ik_drag_to(AppState& state, double x, double y, bool along_view) {
  IkTool& ik = state.ik;
  if (ik.dragged < 0 || !has_joints(state)) {
    ik.hovered = pick_joint_in_depth(state, x, y);
    return false;
  }
  const Eigen::Vector3d forward = view_direction(state);
  if (along_view) {
    // The vertical motion of the cursor pushes the target away (up) or pulls it closer (down), at a rate
    // that matches the plane motion at the target's depth.
    const ScreenPoint now = to_screen(state, world_to_clip(state), ik.target);
    const double pixels = ik.cursor_y - y;
    ik.cursor_y = y;
    if (now.w <= 0.0) return true;
    const double units_per_pixel = 2.0 * now.w * std::tan(state.camera.fov_y / 2.0) / state.scene.height;
    ik.target += forward * pixels * units_per_pixel;
    return true;
  }
  ik.cursor_y = y;
  Eigen::Vector3d origin, direction;
  if (!window_ray(state, x, y, origin, direction)) return true;
  // The plane through the target facing the camera.
  const double facing = direction.dot(forward);
  if (std::abs(facing) < 1e-9) return true;
  const double t = (ik.target - origin).dot(forward) / facing;
  if (t > 0.0 && std::isfinite(t)) ik.target = origin + t * direction;
  return true;
}

bool ik_push(AppState& state, double steps) {
  IkTool& ik = state.ik;
  if (ik.dragged < 0 || !has_joints(state)) return false;
  ik.target += view_direction(state) * (-steps * 0.02 * state.camera.distance);
  return true;
}

void ik_end_drag(AppState& state) { state.ik.dragged = -1; }

namespace {

// The chosen style(s) bound to the character, built when first needed after a change; null without a style or
// when the priors do not fit the character (the panel says why).
const StylePrior* bound_prior(AppState& state) {
  IkTool& ik = state.ik;
  const int count = static_cast<int>(ik.priors.size());
  if (ik.style < 0 || ik.style >= count || !state.character) return nullptr;
  if (ik.bound) return ik.bound.get();
  const Character& c = state.character->character();
  std::vector<WeightedPosePrior> parts = {{&ik.priors[static_cast<std::size_t>(ik.style)], 1.0 - ik.blend}};
  if (ik.blend_style >= 0 && ik.blend_style < count)
    parts.push_back({&ik.priors[static_cast<std::size_t>(ik.blend_style)], ik.blend});
  else
    parts.front().weight = 1.0;
  try {
    ik.bound = make_style_prior(c.skeleton, c.clips.empty() ? nullptr : &c.clips.front(), parts);
  } catch (const std::exception& e) {
    ik.prior_message = e.what();
    ik.style = -1;
  }
  return ik.bound.get();
}

}  // namespace

bool ik_load_prior(AppState& state, const std::string& path) {
  IkTool& ik = state.ik;
  try {
    ik.priors.push_back(read_pose_prior(path));
  } catch (const std::exception& e) {
    ik.prior_message = e.what();
    return false;
  }
  PosePrior& p = ik.priors.back();
  if (p.style.empty()) p.style = std::filesystem::path(path).stem().string();  // the combo's name for it
  ik.prior_message = fmt::format("{}: {} prior of style \"{}\", {} frames", path, p.kind(), p.style, p.training_frames);
  ik.style = static_cast<int>(ik.priors.size()) - 1;
  ik.bound.reset();
  return true;
}

void ik_solve_drag(AppState& state) {
  IkTool& ik = state.ik;
  if (ik.dragged < 0 || !state.character) return;
  const AnimatedCharacter& c = *state.character;
  const Skeleton& s = c.skeleton();
  if (ik.dragged >= s.joint_count() || !ik.target.allFinite()) {
    ik.dragged = -1;
    return;
  }
  if (ik.limits.joints.size() != static_cast<std::size_t>(s.joint_count())) ik.limits = JointLimits(s.joint_count());
  const auto started = std::chrono::steady_clock::now();
  // From the pose on screen (last frame's, with the overrides), in model space.
  const Transform to_model = c.normalization().inverse();
  std::vector<IkEffector> effectors = {{ik.dragged, to_model * ik.target, 1.0}};
  for (std::size_t i = 0; i < ik.pins.size() && i < ik.pin_targets.size(); ++i)
    if (ik.pins[i] != ik.dragged && ik.pins[i] < s.joint_count())
      effectors.push_back({ik.pins[i], to_model * ik.pin_targets[i], 1.0});
  // Edited joints continue from their own angles, so a solve never jumps to another Euler branch.
  std::vector<Eigen::Vector3d> start_degrees(static_cast<std::size_t>(s.joint_count()));
  for (int j = 0; j < s.joint_count(); ++j) {
    const auto it = state.overrides.find(j);
    start_degrees[static_cast<std::size_t>(j)] = it != state.overrides.end() ? it->second : c.local_euler_degrees(j);
  }
  std::vector<Eigen::Vector3d> degrees(static_cast<std::size_t>(s.joint_count()), Eigen::Vector3d::Zero());
  Pose solved;
  IkSolveJob job;
  job.skeleton = &s;
  job.layout = c.character().layout();
  job.start = &c.pose();
  job.effectors = effectors;
  job.chain_length = ik.chain_length;
  job.limits = ik.limits.any_enabled() ? &ik.limits : nullptr;
  job.start_degrees = start_degrees;
  job.workspace = &ik.workspace;
  job.output = &solved;
  job.output_degrees = degrees;
  job.prior = bound_prior(state);
  job.prior_weight = ik.prior_weight;
  // A frame's worth: the drag goes on next frame from where this one stopped.
  job.options.max_iterations = 30;
  // 1e-5 of the character's size, in model units (the normalisation is a uniform scale).
  const double world_to_model = 1.0 / std::max(1e-12, c.normalization().linear().col(0).norm());
  job.options.tolerance = 1e-5 * c.world_bounds().sizes().maxCoeff() * world_to_model;
  ik.last = job.run();
  if (!ik.last.valid) return;
  for (int j : ik.last.moved_joints) {
    const Eigen::Vector3d& before = start_degrees[static_cast<std::size_t>(j)];
    const Eigen::Vector3d& after = degrees[static_cast<std::size_t>(j)];
    if (state.overrides.contains(j) || (after - before).cwiseAbs().maxCoeff() > 1e-9) state.overrides[j] = after;
  }
  ik.last_solve_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
}

void ik_toggle_pin(AppState& state) {
  if (!state.character) return;
  IkTool& ik = state.ik;
  const int joint = ik.hovered >= 0 ? ik.hovered : state.selected_joint;
  if (joint < 0 || joint >= state.character->skeleton().joint_count()) return;
  const auto it = std::lower_bound(ik.pins.begin(), ik.pins.end(), joint);
  if (it != ik.pins.end() && *it == joint)
    ik.pins.erase(it);
  else
    ik.pins.insert(it, joint);
  ik.dragged = -1;  // pin targets are taken when a drag begins
}

void ik_on_character_changed(AppState& state) {
  IkTool& ik = state.ik;
  ik.pins.clear();
  ik.pin_targets.clear();
  ik.hovered = ik.dragged = -1;
  ik.last = {};
  ik.limits_message.clear();
  ik.bound.reset();
  if (!state.character) return;
  const Character& c = state.character->character();
  ik.limits = JointLimits(c.skeleton.joint_count());
  const std::filesystem::path path = joint_limits_path(c.source);
  std::error_code error;
  if (!std::filesystem::exists(path, error)) return;
  try {
    ik.limits = read_joint_limits(c.skeleton, c.layout(), path);
    ik.limits_message = fmt::format("limits from {}", path.string());
  } catch (const std::exception& e) {
    ik.limits_message = e.what();
  }
}

void ik_save_limits(AppState& state) {
  if (!state.character) return;
  const Character& c = state.character->character();
  const std::filesystem::path path = joint_limits_path(c.source);
  try {
    std::error_code error;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), error);
    write_joint_limits(path, c.skeleton, c.layout(), state.ik.limits);
    state.ik.limits_message = fmt::format("saved {}", path.string());
  } catch (const std::exception& e) {
    state.ik.limits_message = e.what();
  }
}

void ik_section(AppState& state) {
  IkTool& ik = state.ik;
  const Skeleton& s = state.character->skeleton();
  if (ik.limits.joints.size() != static_cast<std::size_t>(s.joint_count())) ik.limits = JointLimits(s.joint_count());
  ImGui::Checkbox("Right-drag joints (IK)", &ik.enabled);
  ImGui::SetNextItemWidth(-90.0f);
  ImGui::SliderInt("Chain", &ik.chain_length, 0, 20, ik.chain_length == 0 ? "to the root" : "%d joints");
  const int selected = state.selected_joint;
  if (selected >= 0 && selected < s.joint_count()) {
    const bool pinned = is_pinned(ik, selected);
    if (ImGui::Button(pinned ? "Unpin selected (P)" : "Pin selected (P)")) {
      const int hovered = ik.hovered;
      ik.hovered = -1;  // the button acts on the selected joint
      ik_toggle_pin(state);
      ik.hovered = hovered;
    }
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(ik.pins.empty());
  if (ImGui::Button("Clear pins")) ik.pins.clear();
  ImGui::EndDisabled();
  if (!ik.pins.empty()) {
    std::string names;
    for (int pin : ik.pins) names += (names.empty() ? "" : ", ") + s.joint(pin).name;
    ImGui::TextWrapped("pinned: %s", names.c_str());
  }
  if (ik.last.valid && !ik.last.residuals.empty())
    ImGui::TextColored(ImVec4(0.65f, 0.65f, 0.65f, 1.0f), "last solve: %d iterations, %d DOFs, %.3f ms, off by %.3g",
                       ik.last.iterations, ik.last.degrees_of_freedom, ik.last_solve_ms, ik.last.residuals[0]);
  // Style: the prior the drag follows, a second one to blend with, and the prior's weight.
  ImGui::SetNextItemWidth(-60.0f);
  const bool entered = ImGui::InputText("##prior", &ik.prior_path, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if ((ImGui::Button("Load##prior") || entered) && !ik.prior_path.empty()) ik_load_prior(state, ik.prior_path);
  const auto style_name = [&](int i) {
    return i < 0 ? std::string("none")
                 : fmt::format("{} ({})", ik.priors[static_cast<std::size_t>(i)].style,
                               ik.priors[static_cast<std::size_t>(i)].kind());
  };
  const auto style_combo = [&](const char* label, int& choice) {
    bool changed = false;
    ImGui::SetNextItemWidth(-90.0f);
    if (ImGui::BeginCombo(label, style_name(choice).c_str())) {
      for (int i = -1; i < static_cast<int>(ik.priors.size()); ++i)
        if (ImGui::Selectable(style_name(i).c_str(), i == choice)) {
          changed = choice != i;
          choice = i;
        }
      ImGui::EndCombo();
    }
    return changed;
  };
  if (!ik.priors.empty()) {
    bool changed = style_combo("Style", ik.style);
    if (ik.style >= 0) {
      changed |= style_combo("Blend with", ik.blend_style);
      if (ik.blend_style >= 0) {
        ImGui::SetNextItemWidth(-90.0f);
        changed |= ImGui::SliderFloat("Blend", &ik.blend, 0.0f, 1.0f, "%.2f");
      }
      ImGui::SetNextItemWidth(-90.0f);
      ImGui::SliderFloat("Prior weight", &ik.prior_weight, 0.0f, 10.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
    }
    if (changed) ik.bound.reset();
    if (ik.last.valid && ik.style >= 0)
      ImGui::TextColored(ImVec4(0.65f, 0.65f, 0.65f, 1.0f), "-log p %.4g after %d prior steps", ik.last.prior_energy,
                         ik.last.prior_iterations);
  } else {
    ImGui::TextColored(ImVec4(0.65f, 0.65f, 0.65f, 1.0f), "a pose prior (PRIOR.json): `marionette prior learn`");
  }
  if (!ik.prior_message.empty()) ImGui::TextWrapped("%s", ik.prior_message.c_str());
  // Limits of the selected joint, per Euler axis in its editing order.
  if (selected < 0 || selected >= s.joint_count()) return;
  const EulerOrder order = editing_order(state.character->character().layout(), selected);
  ImGui::TextUnformatted(fmt::format("Limits of {} (degrees)", s.joint(selected).name).c_str());
  for (int k = 0; k < 3; ++k) {
    AxisLimit& limit = ik.limits.joints[static_cast<std::size_t>(selected)][static_cast<std::size_t>(k)];
    const char axis = static_cast<char>('X' + static_cast<int>(order.axes[static_cast<std::size_t>(k)]));
    ImGui::Checkbox(fmt::format("{}##limit{}", axis, k).c_str(), &limit.enabled);
    ImGui::SameLine();
    ImGui::BeginDisabled(!limit.enabled);
    ImGui::SetNextItemWidth(-1.0f);
    float range[2] = {static_cast<float>(limit.min_degrees), static_cast<float>(limit.max_degrees)};
    if (ImGui::DragFloat2(fmt::format("##range{}", k).c_str(), range, 0.5f, -360.0f, 360.0f, "%.1f")) {
      limit.min_degrees = std::min(range[0], range[1]);
      limit.max_degrees = std::max(range[0], range[1]);
    }
    ImGui::EndDisabled();
  }
  if (ImGui::Button("Save limits")) ik_save_limits(state);
  ImGui::SameLine();
  if (ImGui::Button("Reload")) {
    const std::vector<int> pins = ik.pins;
    ik_on_character_changed(state);
    ik.pins = pins;
  }
  if (!ik.limits_message.empty()) ImGui::TextWrapped("%s", ik.limits_message.c_str());
}

void draw_ik_overlay(const AppState& state) {
  if (!has_joints(state)) return;
  const IkTool& ik = state.ik;
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  const Viewport& v = state.scene;
  draw->PushClipRect(ImVec2(static_cast<float>(v.x), static_cast<float>(v.y)),
                     ImVec2(static_cast<float>(v.x + v.width), static_cast<float>(v.y + v.height)));
  const Eigen::Matrix4d to_clip = model_to_clip(state);
  const std::span<const Transform> model = state.character->model();
  const auto at = [&](int joint) {
    return to_screen(state, to_clip, model[static_cast<std::size_t>(joint)].translation());
  };
  for (int pin : ik.pins) {
    if (pin >= static_cast<int>(model.size())) continue;
    const ScreenPoint p = at(pin);
    if (p.w <= 0.0) continue;
    const ImVec2 c(static_cast<float>(p.x), static_cast<float>(p.y));
    // A ring with a needle, open in the middle so the joint (and its selection colour) shows through.
    draw->AddCircle(c, 7.0f, kPinColour, 0, 2.5f);
    draw->AddLine(ImVec2(c.x, c.y + 7.0f), ImVec2(c.x, c.y + 16.0f), kPinColour, 2.5f);
  }
  const int hovered = ik.dragged >= 0 ? ik.dragged : ik.hovered;
  if (hovered >= 0 && hovered < static_cast<int>(model.size())) {
    const ScreenPoint p = at(hovered);
    if (p.w > 0.0)
      draw->AddCircle(ImVec2(static_cast<float>(p.x), static_cast<float>(p.y)), 9.0f, kHoverColour, 0, 2.0f);
  }
  if (ik.dragged >= 0) {
    const ScreenPoint t = to_screen(state, world_to_clip(state), ik.target);
    if (t.w > 0.0) {
      const ImVec2 c(static_cast<float>(t.x), static_cast<float>(t.y));
      draw->AddLine(ImVec2(c.x - 7.0f, c.y), ImVec2(c.x + 7.0f, c.y), kTargetColour, 2.0f);
      draw->AddLine(ImVec2(c.x, c.y - 7.0f), ImVec2(c.x, c.y + 7.0f), kTargetColour, 2.0f);
    }
  }
  draw->PopClipRect();
}

}  // namespace marionette::app
