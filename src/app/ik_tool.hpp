#pragma once
// Inverse kinematics in the app: hover and pick joints on screen (nearest, then nearest the camera), drag one
// with the right button in the camera's plane through it (Shift, or the wheel while dragging: along the
// viewing direction), pin joints so they hold still, and solve every frame while dragging. The solved
// angles go into the joint overrides, so they play, save and key like any edited pose. With a pose prior
// loaded (PRIOR.json, `marionette prior learn`), the drag follows a style: the solve returns the most likely
// pose of that style (or of a blend of two) that reaches the target.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "marionette/ik/ik_solve_job.hpp"
#include "marionette/ik/joint_limits.hpp"
#include "marionette/pose_prior/style_prior.hpp"

namespace marionette::app {

struct AppState;

struct IkTool {
  bool enabled = true;
  int chain_length = 4;   // ancestors of the dragged joint (and of each pin) the solve may turn; 0: all
  std::vector<int> pins;  // joints that hold their world position while another is dragged, sorted
  int hovered = -1;       // the joint under the cursor
  int dragged = -1;       // the joint being dragged, or -1
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // where the dragged joint should be, in the world
  std::vector<Eigen::Vector3d> pin_targets;          // the pins' world positions when the drag began
  double cursor_y = 0.0;                             // the cursor's last height while dragging (window pixels)
  JointLimits limits;                                // one entry per joint of the character; stored beside its file
  std::string limits_message;                        // the last load or save of the limits, for the panel
  IkWorkspace workspace;
  IkResult last;  // of the last solve
  double last_solve_ms = 0.0;
  // Style IK: the priors loaded, the style chosen (-1: none) and another to blend with (-1: none; blend 0 is
  // the first style alone, 1 the other), bound to the character when the choice changes.
  std::vector<PosePrior> priors;
  int style = -1, blend_style = -1;
  float blend = 0.0f, prior_weight = 1.0f;
  std::unique_ptr<StylePrior> bound;
  std::string prior_path, prior_message;
};

// The joint nearest to window point (x, y) within a few pixels; among joints that close to it, the one
// nearest the camera. -1 when there is none.
int pick_joint_in_depth(const AppState& state, double x, double y);

// Right button pressed at (x, y): starts dragging the joint there. False (nothing changed) when there is no
// joint there or IK is off, so the button does what it did before.
bool ik_begin_drag(AppState& state, double x, double y);
// Cursor moved: while dragging moves the target (in the camera plane, or along the viewing direction when
// `along_view`) and returns true; otherwise updates the hovered joint and returns false.
bool ik_drag_to(AppState& state, double x, double y, bool along_view);
// Wheel while dragging: the target moves along the viewing direction; false when not dragging.
bool ik_push(AppState& state, double steps);
void ik_end_drag(AppState& state);
// Solves towards the target once (each frame while dragging) and writes the angles into state.overrides.
void ik_solve_drag(AppState& state);

// Pins the hovered joint (or the selected one when none is hovered), or unpins it.
void ik_toggle_pin(AppState& state);
// A new character: no pins, its stored limits (FILE.limits.json) or none.
void ik_on_character_changed(AppState& state);
void ik_save_limits(AppState& state);
// Reads a pose prior and chooses its style; a failure is shown in the panel. False when it failed.
bool ik_load_prior(AppState& state, const std::string& path);

// ImGui: the panel section, and the markers over the scene (pins, the hovered joint, the drag target).
void ik_section(AppState& state);
void draw_ik_overlay(const AppState& state);

}  // namespace marionette::app
