#pragma once
// Retargeting in the app: a clip file opened onto the loaded character plays on it live, through the two
// skeletons' humanoid maps (RetargetPlayer: each frame retargeted as it is drawn, the feet planted during the
// source's contacts), so a fixed role shows at once. The Retarget panel shows either map role by role, lets
// the user give one role another joint, and saves the map as that file's preset (FILE.humanoid.json beside
// it, humanoid_map_path), which is read back whenever the file is opened again.
#include <memory>
#include <optional>
#include <string>

#include "marionette/character/character.hpp"
#include "marionette/io/humanoid_map_file.hpp"
#include "marionette/retarget/retarget_clip.hpp"

namespace marionette::app {

struct AppState;

// One side of the pair: a skeleton, the pose its map holds on and the map as the user edits it.
struct RetargetSide {
  HumanoidReference reference;
  HumanoidMap map;
  std::string preset;  // where its preset was read from, or empty when the map was found
};

struct RetargetPanel {
  std::string path_field;             // the clip file to open
  std::unique_ptr<Character> source;  // the clip file's character, or none
  int clip = 0;                       // the source clip that plays
  std::optional<RetargetSide> from;   // the clip file's side
  std::optional<RetargetSide> to;     // the loaded character's side
  bool show_source_map = false;       // the panel shows (and edits) the clip file's map, else the character's
  bool plant_feet = true, hand_goals = false;
  std::optional<RetargetRig> rig;  // while both maps have every core role
  std::optional<RetargetPlayer> player;
  Pose pose;
  std::string error;    // why the clip cannot play (a file, a map), shown until the next change
  std::string message;  // the last save or preset read
};

// A new character is loaded: its side (its preset, or the map found), and the clip file, if one is open,
// retargeted onto it.
void retarget_on_character_changed(AppState& state);
// Opens `file` as the clip to play on the loaded character. Errors (unreadable, no clips, not humanoid) go
// to the panel; the character then plays its own clip.
void open_retarget_clip(AppState& state, const std::string& file);
void close_retarget_clip(AppState& state);
// Gives `role` of the side shown `joint` (-1: unmapped). A chain role (spine, neck) becomes the joints from
// the one after the role before it (the hips, the chest) down to `joint`. A change the map cannot take
// (a joint in two roles) is refused with its reason in the panel.
void set_retarget_role(AppState& state, HumanoidRole role, int joint);
// Saves the side shown's map to its preset path, atomically.
void save_retarget_map(AppState& state);
// Whether a retargeted clip is playing, its duration, and its pose at the playhead (null when none plays or
// keys drive the pose).
bool retarget_playing(const AppState& state);
double retarget_duration(const AppState& state);
const Pose* retarget_pose(AppState& state);
// Where the character's hips are in the world while a retargeted clip plays (the camera follows them), or none.
std::optional<Eigen::Vector3d> retarget_world_hips(const AppState& state);

// ImGui: the panel section.
void retarget_section(AppState& state);

}  // namespace marionette::app
