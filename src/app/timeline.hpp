#pragma once
// Keyframing in the app: a timeline strip under the scene. K keys the pose on screen (the clip or the keys at
// the playhead, with the edited joints) at the playhead; keys are selected, dragged (snapping to frames),
// deleted and duplicated on the strip, each with its interpolation and eases; the clip's length, frame rate
// and looping are set there, and the keys saved to and loaded from a project file.
//
// While a character has keys they drive its pose and override its clip (which stays loaded and plays again
// once the keys are cleared); "Clip to keys" turns the clip into keys every 1/N seconds instead.
#include <optional>
#include <string>

#include "marionette/animation/keys.hpp"
#include "marionette/project/document.hpp"

namespace marionette::app {

struct AppState;

struct Timeline {
  KeyedClip clip;
  int selected = -1;           // the selected key, or -1
  bool dragging = false;       // the selected key follows the mouse
  std::string character_spec;  // what a saved project names as its character
  std::string project_path;    // the Save / Load field
  std::string message;         // the last save, load or conversion
  bool message_is_error = false;
  double clip_to_keys_fps = 10.0;
  int strip_height = 0;  // pixels the strip took at the bottom of the window last frame, margins included
};

// Whether the keys drive the pose (there are any).
bool keys_drive_pose(const AppState& state);
// Seconds the playhead runs over: the keys' duration while they drive the pose, else the clip's.
double playback_duration(const AppState& state);

// Keys the pose on screen at the playhead (replacing a key at that time) and selects it; the edited joints
// are in the key now, so their overrides are cleared.
void key_current_pose(AppState& state);
void delete_selected_key(AppState& state);
// A copy of the selected key at the playhead, or one second later when the playhead is on the key.
void duplicate_selected_key(AppState& state);
// Moves the playhead to the previous / next key.
void jump_to_key(AppState& state, int direction);
// Replaces the keys with the current clip sampled every 1 / timeline.clip_to_keys_fps seconds.
void clip_to_keys(AppState& state);
void save_project(AppState& state);
// Asks the app to open the project in the path field (its character, then its keys).
void load_project(AppState& state);

// A new character was opened from `spec` (open_document, whose character is state.character now): the
// project's keys when it was a project, else none. Nothing is read again.
void timeline_on_character_changed(AppState& state, const std::string& spec, std::optional<ProjectKeys> project);
// K, Delete, D, comma and period; returns whether the key did something.
bool timeline_on_key(AppState& state, int key);
// ImGui: the strip and its controls, along the bottom of the scene.
void draw_timeline(AppState& state);

}  // namespace marionette::app
