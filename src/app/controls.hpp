#pragma once
// What the keys, the mouse and the GUI do to the state, each action in one function; the help panel lists
// controls().
#include <span>
#include <string_view>

#include <Eigen/Core>

#include "app/state.hpp"

namespace marionette::app {

struct Control {
  std::string_view keys, action;
};
std::span<const Control> controls();

inline constexpr double kRotationStep = 5.0;  // degrees per arrow key press

void select_joint(AppState& state, int joint);
// The selected joint's Euler angles in degrees, in its editing order: its override, or the sampled pose's.
Eigen::Vector3d joint_angles(const AppState& state);
// Makes the selected joint an override (from its current angles) and sets or turns one of its angles.
void set_joint_angles(AppState& state, const Eigen::Vector3d& degrees);
void rotate_joint(AppState& state, int angle, double degrees);
void reset_joint(AppState& state);  // back to the clip
void toggle_playback(AppState& state);
void turn_camera(AppState& state, double degrees);
void cycle_shading(AppState& state);

// GLFW key codes; returns whether the key did something.
bool on_key(AppState& state, int key, int mods);

// The joint nearest to window point (x, y) in state.scene, within a few pixels (of joints that overlap, the
// one nearest the camera); -1 when none is.
int pick_joint(const AppState& state, double x, double y);

// Mouse buttons as GLFW numbers them (0 left, 1 right, 2 middle); window coordinates.
struct Pointer {
  int button = -1;
  double x = 0.0, y = 0.0;
  double travel = 0.0;  // pixels moved since the press: a click barely moves
};
void on_mouse_press(Pointer& pointer, int button, double x, double y);
// Orbit (left), dolly (right), move up and down (middle).
void on_mouse_move(AppState& state, Pointer& pointer, double x, double y);
// A left click that did not drag selects the joint under it.
void on_mouse_release(AppState& state, Pointer& pointer);
void on_scroll(AppState& state, double steps);

}  // namespace marionette::app
