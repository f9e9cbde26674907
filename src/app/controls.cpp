#include "app/controls.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "marionette/math/transform.hpp"

namespace marionette::app {
namespace {

const auto kControlList = std::to_array<Control>({
    {"1 2 3 4 5", "views: skeleton, CPU LBS, GPU LBS, CPU DQS, GPU DQS"},
    {"6", "play mode on / off (a motion database loaded: --match, the Play panel)"},
    {"Play: W A S D", "move, relative to the camera (gamepad: left stick)"},
    {"Play: Shift / Space", "run / dash, while held (gamepad: right trigger / B)"},
    {"Play: E",
     "strafe, facing the camera's way (side steps turn as the clips do), while held (gamepad: left trigger)"},
    {"Play: T", "next style (gamepad: Y)"},
    {"Play: arrow keys", "orbit the camera (gamepad: right stick)"},
    {"Q / W, click", "select the previous / next joint, or the joint clicked"},
    {"Left / Right", "turn the selected joint about its first Euler axis"},
    {"Up / Down", "... about its second Euler axis"},
    {"PgUp / PgDn", "... about its third Euler axis (5 degrees a press)"},
    {"R", "give the selected joint back to the clip"},
    {"Space", "play / pause"},
    {"K", "key the pose on screen at the playhead (timeline)"},
    {"Del / D", "delete / duplicate the selected key (at the playhead)"},
    {", / .", "jump to the previous / next key"},
    {"Ctrl+S", "save the keys to the timeline's project path"},
    {"Click, drag the strip", "select and move keys (snapping to frames), scrub elsewhere"},
    {"[ / ]", "half / double speed (1/16x to 16x)"},
    {"Left drag", "orbit the camera"},
    {"Right drag a joint", "IK: move it in the view plane (the chain follows; pins hold)"},
    {"Shift+right drag, wheel", "IK: ... along the viewing direction, while dragging"},
    {"P", "pin / unpin the joint under the cursor (or the selected one)"},
    {"Right drag, wheel", "elsewhere: dolly in and out"},
    {"Middle drag", "move the camera up and down"},
    {"Home / End", "turn the camera left / right"},
    {"F", "frame the character"},
    {"C", "shading: light, weight colours, LBS-DQS difference"},
    {"A", "joint axes"},
    {"X", "skeleton over the skin"},
    {"B", "bind pose"},
    {"G", "ground grid"},
    {"Tab", "hide / show the panels"},
    {"H, F1", "this help"},
    {"Ctrl+O", "file browser"},
    {"Drop a file", "open it (also: the path field, Recent, the command line)"},
    {"Ctrl+Q", "quit"},
});

int joint_count(const AppState& state) { return state.character ? state.character->skeleton().joint_count() : 0; }

}  // namespace

std::span<const Control> controls() { return kControlList; }

void select_joint(AppState& state, int joint) {
  const int n = joint_count(state);
  if (n > 0) state.selected_joint = ((joint % n) + n) % n;
}

Eigen::Vector3d joint_angles(const AppState& state) {
  if (const auto it = state.overrides.find(state.selected_joint); it != state.overrides.end()) return it->second;
  return state.character->local_euler_degrees(state.selected_joint);
}

void set_joint_angles(AppState& state, const Eigen::Vector3d& degrees) {
  if (joint_count(state) > 0) state.overrides[state.selected_joint] = degrees;
}

void rotate_joint(AppState& state, int angle, double degrees) {
  if (joint_count(state) == 0) return;
  Eigen::Vector3d angles = joint_angles(state);
  angles[angle] = std::remainder(angles[angle] + degrees, 360.0);
  set_joint_angles(state, angles);
}

void reset_joint(AppState& state) { state.overrides.erase(state.selected_joint); }

void toggle_playback(AppState& state) {
  Playback& p = state.playback;
  p.animate = !p.animate;
  // A clip that stopped at its end plays again from the start.
  if (p.animate && !p.loop && state.character && p.time >= playback_duration(state)) p.time = 0.0;
}

void turn_camera(AppState& state, double degrees) {
  state.camera.orbit(static_cast<float>(degrees * kDegreesToRadians), 0.0f);
}

void cycle_shading(AppState& state) {
  state.draw.shading = static_cast<Shading>((static_cast<int>(state.draw.shading) + 1) % 3);
}

bool on_key(AppState& state, int key, int mods) {
  const bool control = (mods & GLFW_MOD_CONTROL) != 0;
  if (control) {
    if (key == GLFW_KEY_Q)
      state.quit = true;
    else if (key == GLFW_KEY_O)
      state.show_browser = !state.show_browser;
    else if (key == GLFW_KEY_S)
      save_project(state);
    else
      return false;
    return true;
  }
  if (key == GLFW_KEY_6) {
    toggle_play_mode(state);
    return true;
  }
  // Play mode polls its keys every frame: they do nothing else meanwhile.
  if (state.play.active && is_play_key(key)) return true;
  if (key >= GLFW_KEY_1 && key < GLFW_KEY_1 + kViewCount) {
    state.draw.view = static_cast<View>(key - GLFW_KEY_1);
    return true;
  }
  if (timeline_on_key(state, key)) return true;
  switch (key) {
    case GLFW_KEY_Q: select_joint(state, state.selected_joint - 1); break;
    case GLFW_KEY_W: select_joint(state, state.selected_joint + 1); break;
    case GLFW_KEY_RIGHT: rotate_joint(state, 0, kRotationStep); break;
    case GLFW_KEY_LEFT: rotate_joint(state, 0, -kRotationStep); break;
    case GLFW_KEY_UP: rotate_joint(state, 1, kRotationStep); break;
    case GLFW_KEY_DOWN: rotate_joint(state, 1, -kRotationStep); break;
    case GLFW_KEY_PAGE_UP: rotate_joint(state, 2, kRotationStep); break;
    case GLFW_KEY_PAGE_DOWN: rotate_joint(state, 2, -kRotationStep); break;
    case GLFW_KEY_R: reset_joint(state); break;
    case GLFW_KEY_P: ik_toggle_pin(state); break;
    case GLFW_KEY_SPACE: toggle_playback(state); break;
    case GLFW_KEY_LEFT_BRACKET: state.playback.speed_exponent = std::max(state.playback.speed_exponent - 1, -4); break;
    case GLFW_KEY_RIGHT_BRACKET: state.playback.speed_exponent = std::min(state.playback.speed_exponent + 1, 4); break;
    case GLFW_KEY_HOME: turn_camera(state, -15.0); break;
    case GLFW_KEY_END: turn_camera(state, 15.0); break;
    case GLFW_KEY_F: state.frame_camera = true; break;
    case GLFW_KEY_C: cycle_shading(state); break;
    case GLFW_KEY_A: state.draw.joint_axes = !state.draw.joint_axes; break;
    case GLFW_KEY_X: state.draw.skeleton_over_skin = !state.draw.skeleton_over_skin; break;
    case GLFW_KEY_B: state.bind_pose = !state.bind_pose; break;
    case GLFW_KEY_G: state.draw.grid = !state.draw.grid; break;
    case GLFW_KEY_TAB: state.show_gui = !state.show_gui; break;
    case GLFW_KEY_H:
    case GLFW_KEY_F1: state.show_help = !state.show_help; break;
    default: return false;
  }
  return true;
}

// Depth-aware since inverse kinematics came (ik_tool.hpp): the same picking for clicks and drags.
int pick_joint(const AppState& state, double x, double y) { return pick_joint_in_depth(state, x, y); }

void on_mouse_press(Pointer& pointer, int button, double x, double y) { pointer = {button, x, y, 0.0}; }

void on_mouse_move(AppState& state, Pointer& pointer, double x, double y) {
  const double dx = x - pointer.x, dy = y - pointer.y;
  pointer.x = x;
  pointer.y = y;
  if (pointer.button < 0) return;
  pointer.travel += std::hypot(dx, dy);
  OrbitCamera& camera = state.camera;
  if (pointer.button == GLFW_MOUSE_BUTTON_LEFT) {
    camera.orbit(static_cast<float>(-dx * 0.008), static_cast<float>(dy * 0.008));
  } else if (pointer.button == GLFW_MOUSE_BUTTON_RIGHT) {
    camera.dolly(static_cast<float>(std::exp(dy * 0.01)));
  } else if (pointer.button == GLFW_MOUSE_BUTTON_MIDDLE) {
    camera.target.y() += static_cast<float>(dy * 0.002) * camera.distance;
  }
}

void on_mouse_release(AppState& state, Pointer& pointer) {
  if (pointer.button == GLFW_MOUSE_BUTTON_LEFT && pointer.travel < 4.0) {
    const int joint = pick_joint(state, pointer.x, pointer.y);
    if (joint >= 0) state.selected_joint = joint;
  }
  pointer.button = -1;
}

void on_scroll(AppState& state, double steps) { state.camera.dolly(static_cast<float>(std::pow(0.9, steps))); }

}  // namespace marionette::app
