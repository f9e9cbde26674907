#include "app/play_mode.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include "app/state.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/io/motion_database_file.hpp"
#include "marionette/retarget/humanoid_map.hpp"

namespace marionette::app {
namespace {

const ImVec4 kErrorColour(1.0f, 0.42f, 0.36f, 1.0f);
const ImVec4 kDimColour(0.65f, 0.65f, 0.65f, 1.0f);

// The debug drawing's colours.
const Eigen::Vector4f kDesired(0.25f, 0.80f, 1.00f, 1.0f);   // the controller's predicted trajectory
const Eigen::Vector4f kMatched(1.00f, 0.45f, 0.85f, 1.0f);   // the playing frame's future in the database
const Eigen::Vector4f kContact(0.35f, 1.00f, 0.35f, 1.0f);   // a foot on the ground
const Eigen::Vector4f kAirborne(0.60f, 0.60f, 0.60f, 0.8f);  // a foot off it
const Eigen::Vector4f kLocked(1.00f, 0.55f, 0.10f, 1.0f);    // a locked foot, and where it is held

constexpr double kMaxStep = 1.0 / 20.0;  // seconds: a slow frame does not throw the character
constexpr double kStickDeadZone = 0.15;  // of a gamepad stick's travel
constexpr double kOrbitYawSpeed = 2.5;   // radians per second at full stick
constexpr double kOrbitPitchSpeed = 1.2;

Eigen::Vector2d dead_zone(double x, double y) {
  const Eigen::Vector2d v(x, y);
  const double length = v.norm();
  if (length < kStickDeadZone) return Eigen::Vector2d::Zero();
  return v / length * std::min(1.0, (length - kStickDeadZone) / (1.0 - kStickDeadZone));
}

Eigen::Quaterniond heading_rotation(double heading) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitY()));
}

// The camera's forward direction on the ground (x, z) and its heading (radians about +Y from +Z).
Eigen::Vector2d camera_forward(const OrbitCamera& camera) {
  return {-std::sin(static_cast<double>(camera.yaw)), -std::cos(static_cast<double>(camera.yaw))};
}

void reset_character(PlayMode& p) {
  p.rig.reset();
  p.character.reset();
  p.to_model = Transform::Identity();
}

// Builds the rig from the database's skeleton to `target`; throws std::invalid_argument when it is not humanoid.
void build_rig(PlayMode& p, const Character& target) {
  const MotionDatabase& db = *p.database;
  const HumanoidReference reference =
      find_humanoid_reference(target.skeleton, target.clips.empty() ? nullptr : &target.clips.front(), std::nullopt);
  if (!reference.detection.map.missing_core_roles().empty())
    throw std::invalid_argument(
        fmt::format("{}: not humanoid (no full humanoid map): the built-in character plays", target.source));
  const Pose db_reference = database_reference_pose(db);
  p.rig = build_retarget_rig({&db.skeleton, &db.map, &db_reference, nullptr},
                             {&target.skeleton, &reference.detection.map, &reference.pose, target.layout()});
  const RetargetRig& rig = *p.rig;
  p.to_model = Transform::Identity();
  p.to_model.linear() = rig.leg_ratio * rig.target_from_source.toRotationMatrix();
  p.to_model.translation() = rig.target_hips_reference - p.to_model.linear() * rig.source_hips_reference;
  p.pose = Pose(target.skeleton.joint_count());
  RetargetJob{&rig, &p.output.pose, {}, &p.workspace, &p.pose}.run();
}

void pose_shown_character(PlayMode& p) {
  if (p.rig)
    RetargetJob{&*p.rig, &p.output.pose, {}, &p.workspace, &p.pose}.run();
  else
    p.pose = p.output.pose;
}

void arrow(Overlay& o, const Transform& to_model, const Eigen::Vector3d& from, const Eigen::Vector3d& direction,
           double length, const Eigen::Vector4f& colour) {
  const Eigen::Vector3d d(direction.x(), 0.0, direction.z());
  if (d.norm() < 1e-9) return;
  const Eigen::Vector3d tip = from + length * d.normalized();
  const Eigen::Vector3d side = Eigen::Vector3d::UnitY().cross(d.normalized());
  const auto m = [&](const Eigen::Vector3d& v) { return (to_model * v).cast<float>().eval(); };
  o.line(m(from), m(tip), colour);
  o.line(m(tip), m(tip - 0.3 * length * d.normalized() + 0.2 * length * side), colour);
  o.line(m(tip), m(tip - 0.3 * length * d.normalized() - 0.2 * length * side), colour);
}

void build_overlay(PlayMode& p) {
  Overlay& o = p.overlay;
  o.clear();
  const MotionDatabase& db = *p.database;
  const MatchingState& s = p.state;
  const Transform& t = p.to_model;
  const auto m = [&](const Eigen::Vector3d& v) { return (t * v).cast<float>().eval(); };
  const double arrow_length = 0.4 * db.leg_length;
  const auto trajectory = [&](const Eigen::Vector3d& start, const Eigen::Vector3d& start_direction,
                              std::span<const Eigen::Vector3d> positions, std::span<const Eigen::Vector3d> directions,
                              const Eigen::Vector4f& colour) {
    Eigen::Vector3d last = start;
    arrow(o, t, start, start_direction, arrow_length, colour);
    for (std::size_t i = 0; i < positions.size(); ++i) {
      o.line(m(last), m(positions[i]), colour);
      o.point(m(positions[i]), colour, 9.0f);
      arrow(o, t, positions[i], directions[i], arrow_length, colour);
      last = positions[i];
    }
  };
  const auto ground = [](Eigen::Vector3d v) {
    v.y() = 0.0;
    return v;
  };
  if (p.draw_desired) {
    const Eigen::Vector3d facing = heading_rotation(s.simulation_facing.angle) * Eigen::Vector3d::UnitZ();
    trajectory(ground(s.simulation.position), facing, s.predicted_positions, s.predicted_directions, kDesired);
  }
  if (p.draw_matched) {
    // The playing frame's own future in its clip, carried from its ground frame to the animated root.
    const int f = std::clamp(static_cast<int>(s.frame), 0, db.frame_count() - 1);
    const MotionRange& range = db.range_of(f);
    const Eigen::Quaterniond here = heading_rotation(s.root_facing) * db.root_facings[f].cast<double>().inverse();
    const Eigen::Vector3d origin = db.root_positions[f].cast<double>();
    std::array<Eigen::Vector3d, 3> positions{}, directions{};
    for (std::size_t i = 0; i < kTrajectorySeconds.size(); ++i) {
      const int g = std::min(f + static_cast<int>(std::lround(kTrajectorySeconds[i] * db.fps)), range.end - 1);
      positions[i] = ground(s.root_position) + here * (db.root_positions[g].cast<double>() - origin);
      positions[i].y() = 0.0;
      directions[i] = here * (db.root_facings[g].cast<double>() * Eigen::Vector3d::UnitZ());
    }
    trajectory(ground(s.root_position), heading_rotation(s.root_facing) * Eigen::Vector3d::UnitZ(), positions,
               directions, kMatched);
  }
  if (p.draw_feet) {
    const std::array<HumanoidRole, 2> feet = {HumanoidRole::LeftFoot, HumanoidRole::RightFoot};
    for (int i = 0; i < 2; ++i) {
      const int joint = db.map.joint(feet[i]);
      if (joint < 0 || joint >= static_cast<int>(p.output.model.size())) continue;
      const MatchingState::Foot& foot = s.feet[i];
      const Eigen::Vector3d at = p.output.model[joint].translation();
      o.point(m(at), foot.locked ? kLocked : foot.contact ? kContact : kAirborne, 14.0f);
      if (foot.locked) {
        o.point(m(foot.lock_position), kLocked, 7.0f);
        o.line(m(foot.lock_position), m(ground(foot.lock_position)), kLocked);
        const Eigen::Vector3d g = ground(foot.lock_position);
        const double r = 0.08 * db.leg_length;
        o.line(m(g - Eigen::Vector3d(r, 0, 0)), m(g + Eigen::Vector3d(r, 0, 0)), kLocked);
        o.line(m(g - Eigen::Vector3d(0, 0, r)), m(g + Eigen::Vector3d(0, 0, r)), kLocked);
      }
    }
  }
}

}  // namespace

const char* play_character_name(PlayCharacter character) {
  constexpr std::array<const char*, kPlayCharacterCount> names = {"database skeleton", "built-in", "file open"};
  return names[static_cast<int>(character)];
}

void load_play_database(AppState& state, const std::string& path) {
  PlayMode& p = state.play;
  p.path_field = path;
  try {
    auto db = std::make_unique<MotionDatabase>(read_motion_database(path));
    MatchingDatabase matching = prepare_matching_database(*db, p.options.weights);
    p.database = std::move(db);
    p.matching = std::move(matching);
    p.state = start_matching(p.matching, Eigen::Vector3d::Zero(), 0.0);
    p.output = MatchingOutput();
    p.input = MatchingInput();
    p.style = 0;
    p.travelled = 0.0;
    MatchingUpdateJob{&p.matching, &p.options, p.input, 1.0 / 60.0, &p.state, &p.output}.run();
    p.source = path;
    p.error.clear();
    fmt::print(stderr, "marionette: loaded the motion database {} ({} frames, {} clips)\n", path,
               p.database->frame_count(), p.database->ranges.size());
    show_play_character(state, p.shown);
  } catch (const std::exception& e) {
    p.error = e.what();
    fmt::print(stderr, "marionette: {}\n", e.what());
  }
}

void set_play_weights(AppState& state, const FeatureWeights& weights) {
  PlayMode& p = state.play;
  p.options.weights = weights;
  // Frames keep their indices: the state playing stays valid.
  if (p.database) p.matching = prepare_matching_database(*p.database, weights);
}

void toggle_play_mode(AppState& state) {
  PlayMode& p = state.play;
  if (!p.database) {
    p.active = false;
    p.error = "no motion database: load one (.mmdb, from `marionette match build`) in the Play panel or --match";
    return;
  }
  p.active = !p.active;
  state.frame_camera = true;
  state.follow = true;
}

void show_play_character(AppState& state, PlayCharacter character) {
  PlayMode& p = state.play;
  reset_character(p);
  p.shown = character;
  ++state.character_generation;
  state.frame_camera = true;
  if (!p.database) return;
  const MotionDatabase& db = *p.database;
  try {
    if (character == PlayCharacter::Database) {
      Character c;
      c.source = p.source;
      c.skeleton = db.skeleton;
      p.pose = p.output.pose;
      p.character = std::make_unique<AnimatedCharacter>(std::move(c), &p.pose);
    } else if (character == PlayCharacter::Builtin || !state.character) {
      p.character = std::make_unique<AnimatedCharacter>(builtin_character());
      build_rig(p, p.character->character());
    } else {
      build_rig(p, state.character->character());
    }
  } catch (const std::exception& e) {
    p.error = e.what();
    fmt::print(stderr, "marionette: {}\n", e.what());
    if (character == PlayCharacter::Loaded) show_play_character(state, PlayCharacter::Builtin);
  }
}

AnimatedCharacter* shown_character(AppState& state) {
  if (state.play.active && state.play.character) return state.play.character.get();
  return state.character.get();
}

PlayControls read_play_controls(GLFWwindow* window, bool keyboard) {
  PlayControls c;
  const auto down = [&](int key) { return keyboard && glfwGetKey(window, key) == GLFW_PRESS; };
  const auto axis = [&](int plus, int minus) { return (down(plus) ? 1.0 : 0.0) - (down(minus) ? 1.0 : 0.0); };
  c.move = {axis(GLFW_KEY_D, GLFW_KEY_A), axis(GLFW_KEY_W, GLFW_KEY_S)};
  c.orbit = {axis(GLFW_KEY_RIGHT, GLFW_KEY_LEFT), axis(GLFW_KEY_DOWN, GLFW_KEY_UP)};
  c.run = down(GLFW_KEY_LEFT_SHIFT) || down(GLFW_KEY_RIGHT_SHIFT);
  c.dash = down(GLFW_KEY_SPACE);
  c.strafe = down(GLFW_KEY_E);
  c.cycle_style = down(GLFW_KEY_T);
  for (int j = GLFW_JOYSTICK_1; j <= GLFW_JOYSTICK_LAST; ++j) {
    GLFWgamepadstate pad;
    if (glfwJoystickIsGamepad(j) != GLFW_TRUE || glfwGetGamepadState(j, &pad) != GLFW_TRUE) continue;
    add_gamepad(pad, glfwGetGamepadName(j), c);
    break;
  }
  if (c.move.norm() > 1.0) c.move.normalize();
  return c;
}

void add_gamepad(const GLFWgamepadstate& pad, const char* name, PlayControls& c) {
  c.gamepad = name;
  // GLFW's sticks read +y down.
  const Eigen::Vector2d left = dead_zone(pad.axes[GLFW_GAMEPAD_AXIS_LEFT_X], -pad.axes[GLFW_GAMEPAD_AXIS_LEFT_Y]);
  const Eigen::Vector2d right = dead_zone(pad.axes[GLFW_GAMEPAD_AXIS_RIGHT_X], pad.axes[GLFW_GAMEPAD_AXIS_RIGHT_Y]);
  if (left.squaredNorm() > 0.0) c.move = left;
  if (right.squaredNorm() > 0.0) c.orbit = right;
  // Triggers rest at -1 and read +1 fully pressed: past halfway counts.
  c.run = c.run || pad.axes[GLFW_GAMEPAD_AXIS_RIGHT_TRIGGER] > 0.0f;
  c.strafe = c.strafe || pad.axes[GLFW_GAMEPAD_AXIS_LEFT_TRIGGER] > 0.0f;
  c.dash = c.dash || pad.buttons[GLFW_GAMEPAD_BUTTON_B] == GLFW_PRESS;
  c.cycle_style = c.cycle_style || pad.buttons[GLFW_GAMEPAD_BUTTON_Y] == GLFW_PRESS;
}

bool is_play_key(int key) {
  switch (key) {
    case GLFW_KEY_W:
    case GLFW_KEY_A:
    case GLFW_KEY_S:
    case GLFW_KEY_D:
    case GLFW_KEY_E:
    case GLFW_KEY_T:
    case GLFW_KEY_SPACE:
    case GLFW_KEY_LEFT_SHIFT:
    case GLFW_KEY_RIGHT_SHIFT:
    case GLFW_KEY_LEFT:
    case GLFW_KEY_RIGHT:
    case GLFW_KEY_UP:
    case GLFW_KEY_DOWN: return true;
    default: return false;
  }
}

void update_play_mode(AppState& state, const PlayControls& controls, double seconds) {
  PlayMode& p = state.play;
  p.gamepad = controls.gamepad != nullptr ? controls.gamepad : "";
  if (!p.active || !p.database) return;
  const double dt = std::min(seconds, kMaxStep);
  if (dt <= 0.0) return;
  state.camera.orbit(static_cast<float>(-controls.orbit.x() * kOrbitYawSpeed * dt),
                     static_cast<float>(controls.orbit.y() * kOrbitPitchSpeed * dt));
  // The camera's directions on the ground, in the world shown, taken back to the database's: a retargeted
  // character may face another way in its model space (to_model turns and scales the database's world).
  const Eigen::Matrix3d to_database = p.to_model.linear().inverse();
  const auto in_database = [&](const Eigen::Vector2d& shown) {
    const Eigen::Vector3d d = to_database * Eigen::Vector3d(shown.x(), 0.0, shown.y());
    const Eigen::Vector2d ground(d.x(), d.z());
    return ground.norm() > 1e-9 ? Eigen::Vector2d(ground.normalized()) : Eigen::Vector2d::Zero();
  };
  const Eigen::Vector2d shown_forward = camera_forward(state.camera);
  const Eigen::Vector2d forward = in_database(shown_forward);
  const Eigen::Vector2d right = in_database({-shown_forward.y(), shown_forward.x()});
  const bool cycle = controls.cycle_style && !p.style_key_down;
  p.style_key_down = controls.cycle_style;
  const int styles = std::max<int>(1, static_cast<int>(p.database->styles.size()));
  if (cycle) p.style = (p.style + 1) % styles;
  p.style = std::clamp(p.style, 0, styles - 1);

  MatchingInput input;
  input.stick = controls.move.y() * forward + controls.move.x() * right;
  input.run = controls.run;
  input.dash = controls.dash;
  input.strafe = controls.strafe;
  if (controls.strafe) input.strafe_facing = std::atan2(forward.x(), forward.y());
  input.style = p.style;
  const Eigen::Vector3d before = p.state.root_position;
  if (!MatchingUpdateJob{&p.matching, &p.options, input, dt, &p.state, &p.output}.run()) return;
  p.input = input;
  const Eigen::Vector3d step = p.state.root_position - before;
  p.travelled += std::hypot(step.x(), step.z());
  pose_shown_character(p);
  build_overlay(p);
}

Eigen::Vector3d play_world_root(AppState& state) {
  const AnimatedCharacter* shown = shown_character(state);
  const PlayMode& p = state.play;
  if (shown == nullptr || !p.database) return Eigen::Vector3d::Zero();
  return shown->normalization() * (p.to_model * p.state.root_position);
}

PoseRequest play_pose_request(const AppState& state) {
  PoseRequest request;
  request.pose = &state.play.pose;
  return request;
}

void play_section(AppState& state) {
  PlayMode& p = state.play;
  ImGui::SetNextItemWidth(-60.0f);
  const bool entered = ImGui::InputText("##database", &p.path_field, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if ((ImGui::Button("Load") || entered) && !p.path_field.empty()) load_play_database(state, p.path_field);
  if (!p.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kErrorColour);
    ImGui::TextWrapped("%s", p.error.c_str());
    ImGui::PopStyleColor();
    if (ImGui::SmallButton("Dismiss##play")) p.error.clear();
  }
  if (!p.database) {
    ImGui::TextColored(kDimColour, "a motion database (.mmdb): `marionette match build`");
    return;
  }
  const MotionDatabase& db = *p.database;
  ImGui::TextColored(kDimColour, "%d frames, %zu clips, %zu styles", db.frame_count(), db.ranges.size(),
                     db.styles.size());
  if (bool active = p.active; ImGui::Checkbox("Play (6)", &active)) toggle_play_mode(state);
  ImGui::SameLine();
  ImGui::TextColored(kDimColour, "%s", p.gamepad.empty() ? "no gamepad" : p.gamepad.c_str());
  ImGui::SetNextItemWidth(-80.0f);
  if (ImGui::BeginCombo("Character", play_character_name(p.shown))) {
    for (int c = 0; c < kPlayCharacterCount; ++c) {
      const auto character = static_cast<PlayCharacter>(c);
      if (ImGui::Selectable(play_character_name(character), character == p.shown))
        show_play_character(state, character);
    }
    ImGui::EndCombo();
  }
  ImGui::SetNextItemWidth(-80.0f);
  if (!db.styles.empty() && ImGui::BeginCombo("Style (T)", db.styles[p.style].c_str())) {
    for (int s = 0; s < static_cast<int>(db.styles.size()); ++s)
      if (ImGui::Selectable(db.styles[s].c_str(), s == p.style)) p.style = s;
    ImGui::EndCombo();
  }
  ImGui::TextUnformatted("Search");
  ImGui::SameLine();
  if (ImGui::RadioButton("Boxes", p.options.search == SearchMethod::Boxes)) p.options.search = SearchMethod::Boxes;
  ImGui::SameLine();
  if (ImGui::RadioButton("Brute force", p.options.search == SearchMethod::BruteForce))
    p.options.search = SearchMethod::BruteForce;
  ImGui::Checkbox("Foot locking", &p.options.foot_locking);
  if (ImGui::TreeNode("Feature weights")) {
    // Applied when a slider is let go: each change rebuilds the search data.
    FeatureWeights weights = p.options.weights;
    bool changed = false;
    for (int g = 0; g < kFeatureGroupCount; ++g) {
      constexpr double kLeast = 0.0, kMost = 5.0;  // ctrl+click types a value up to kMaxFeatureWeight
      ImGui::SetNextItemWidth(-150.0f);
      ImGui::SliderScalar(std::string(feature_group_name(static_cast<FeatureGroup>(g))).c_str(), ImGuiDataType_Double,
                          &weights.weights[g], &kLeast, &kMost, "%.2f");
      weights.weights[g] = std::clamp(weights.weights[g], 0.0, kMaxFeatureWeight);
      changed |= ImGui::IsItemDeactivatedAfterEdit();
      p.options.weights.weights[g] = weights.weights[g];
    }
    if (ImGui::SmallButton("Defaults")) weights = FeatureWeights{}, changed = true;
    if (changed) set_play_weights(state, weights);
    ImGui::TreePop();
  }
  ImGui::Checkbox("Desired", &p.draw_desired);
  ImGui::SameLine();
  ImGui::Checkbox("Matched", &p.draw_matched);
  ImGui::SameLine();
  ImGui::Checkbox("Feet", &p.draw_feet);

  const MatchingState& s = p.state;
  const int frame = std::clamp(static_cast<int>(s.frame), 0, db.frame_count() - 1);
  const MotionRange& range = db.range_of(frame);
  ImGui::TextWrapped("%s", range.name.c_str());
  const std::string style =
      range.style >= 0 && range.style < static_cast<int>(db.styles.size()) ? db.styles[range.style] : std::string("?");
  ImGui::Text("frame %d (%d of %d), %s, %s", frame, frame - range.begin, range.end - range.begin,
              std::string(gait_name(range.gait)).c_str(), style.c_str());
  std::string tags;
  for (int g = 0; g < kGaitCount; ++g)
    if ((db.tags[frame] & gait_bit(static_cast<Gait>(g))) != 0)
      tags += fmt::format(" {}", gait_name(static_cast<Gait>(g)));
  for (int t = 0; t < static_cast<int>(db.styles.size()); ++t)
    if ((db.tags[frame] & style_tag(t)) != 0) tags += " " + db.styles[t];
  ImGui::TextColored(kDimColour, "tags:%s", tags.c_str());
  ImGui::Text("searches %d, transitions %d", s.searches, s.transitions);
  if (s.last_search.frame >= 0)
    ImGui::Text("last search: cost %.3f, %.1f us", static_cast<double>(s.last_search.cost), s.last_search_microseconds);
  else
    ImGui::Text("last search: none better, %.1f us", s.last_search_microseconds);
  const Eigen::Vector3d v = s.simulation.velocity;
  const double speed = std::hypot(v.x(), v.z());
  ImGui::Text("speed %.2f m/s (%.0f units/s)%s%s", speed * db.cm_per_unit / 100.0, speed,
              p.input.strafe ? ", strafing" : "", p.input.run ? ", running" : "");
  const std::array<const char*, 2> sides = {"left", "right"};
  for (int i = 0; i < 2; ++i)
    ImGui::TextColored(kDimColour, "%s foot: %s%s", sides[i], s.feet[i].contact ? "contact" : "in the air",
                       s.feet[i].locked ? ", locked" : "");
}

}  // namespace marionette::app
