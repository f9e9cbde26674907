#pragma once
// Play mode (key 6): a motion-matching character (motion_matching/matching_character.hpp) steered by the
// keyboard (WASD, Shift runs, Space dashes, E strafes, T cycles the style) or a gamepad (GLFW's gamepad API:
// the left stick moves, the right stick orbits the camera, the right trigger runs, the left trigger strafes,
// B dashes, Y cycles the style), the stick taken relative to the camera. One update per displayed frame.
// The character shown is the database's skeleton, the built-in character or the file open in the window
// (when humanoid), the last two retargeted live from the database's skeleton.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "marionette/motion_matching/matching_character.hpp"
#include "marionette/playback/animated_character.hpp"
#include "marionette/render/renderer.hpp"
#include "marionette/retarget/retarget_job.hpp"

struct GLFWwindow;
struct GLFWgamepadstate;

namespace marionette::app {

struct AppState;

enum class PlayCharacter : std::uint8_t { Database, Builtin, Loaded };
inline constexpr int kPlayCharacterCount = 3;
const char* play_character_name(PlayCharacter character);  // "database skeleton", "built-in", "file open"

// What the player asks for this frame, before it is made camera-relative.
struct PlayControls {
  Eigen::Vector2d move = Eigen::Vector2d::Zero();   // x right, y forward, length 0..1
  Eigen::Vector2d orbit = Eigen::Vector2d::Zero();  // the right stick: yaw, pitch, -1..1
  bool run = false, dash = false, strafe = false;
  bool cycle_style = false;       // held: the style changes where it goes down
  const char* gamepad = nullptr;  // the gamepad read, if any
};

struct PlayMode {
  bool active = false;
  std::string path_field;                    // the Play panel's database path field
  std::string error;                         // why the last database failed to load
  std::string source;                        // the database loaded
  std::unique_ptr<MotionDatabase> database;  // stays where it is: `matching` points into it
  MatchingDatabase matching;
  MatchingOptions options;
  MatchingState state;
  MatchingOutput output;
  MatchingInput input;  // the last frame's
  int style = 0;

  // The character shown, and how the database's pose reaches it.
  PlayCharacter shown = PlayCharacter::Loaded;
  std::unique_ptr<AnimatedCharacter> character;  // the database's skeleton or the built-in; null: the file open
  std::optional<RetargetRig> rig;                // none for the database's skeleton
  RetargetWorkspace workspace;
  Pose pose;  // the shown character's pose
  // The database's space to the shown character's model space (the hips' mapping of retargeting, applied to
  // the debug drawing).
  Transform to_model = Transform::Identity();

  // Debug drawing.
  bool draw_desired = true, draw_matched = true, draw_feet = true;
  Overlay overlay;

  // Input.
  std::string gamepad;  // the name of the gamepad read, empty without one
  bool style_key_down = false;
  double travelled = 0.0;  // the root's path length since the database was loaded (database units)
};

// Reads a database (.mmdb) and starts a character at the origin; on failure sets play.error and keeps what
// was loaded before.
void load_play_database(AppState& state, const std::string& path);
void toggle_play_mode(AppState& state);
// New feature weights: the search data rebuilt for them (tens of milliseconds on a large database), the
// character carrying on from where it is.
void set_play_weights(AppState& state, const FeatureWeights& weights);
// Rebuilds the shown character (after the file open changes, or a different choice of character); a file
// that is not humanoid falls back to the built-in character, with the reason in play.error.
void show_play_character(AppState& state, PlayCharacter character);
// The character the scene draws: play mode's where it shows one of its own, else the file open.
AnimatedCharacter* shown_character(AppState& state);

// The keyboard and the first gamepad, as play mode reads them (held keys are polled).
PlayControls read_play_controls(GLFWwindow* window, bool keyboard);
// A gamepad's state onto the keyboard's controls: the left stick moves (outside a dead zone), the right
// orbits, the right trigger runs, the left strafes, B dashes, Y cycles the style.
void add_gamepad(const GLFWgamepadstate& pad, const char* name, PlayControls& controls);
// Keys that play mode takes from the shortcuts while active.
bool is_play_key(int key);
// One update of `seconds` (clamped to 1/20 s): the controls made camera-relative, the camera orbited, the
// matching updated, the shown character posed, the overlay rebuilt.
void update_play_mode(AppState& state, const PlayControls& controls, double seconds);
// Where the character stands (the animated root), in the world of the character shown.
Eigen::Vector3d play_world_root(AppState& state);
// The pose request that shows play mode's pose.
PoseRequest play_pose_request(const AppState& state);

void play_section(AppState& state);  // the Play panel (gui)

}  // namespace marionette::app
