#pragma once
// Everything the app knows, in one place. Input and the GUI change it; each frame then flows one way:
// character -> pose (clip at playback.time, with the joint overrides) -> skinned mesh -> pixels.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/capture_panel.hpp"
#include "app/files.hpp"
#include "app/timeline.hpp"
#include "app/ik_tool.hpp"
#include "app/play_mode.hpp"
#include "app/retarget_panel.hpp"
#include "marionette/playback/animated_character.hpp"
#include "marionette/render/camera.hpp"
#include "marionette/render/renderer.hpp"

namespace marionette::app {

struct Playback {
  bool animate = true;
  bool loop = true;
  double time = 0.0;       // seconds into the clip
  int speed_exponent = 0;  // speed 2^k, k in [-4, 4]: 1/16x to 16x
  int clip = 0;
};

struct Timings {  // milliseconds, smoothed
  double frame = 0.0;
  double cpu_skinning = 0.0;
  double gpu = 0.0;
};

struct AppState {
  std::unique_ptr<AnimatedCharacter> character;
  JointOverrides overrides;
  Timeline timeline;       // keys laid on the character: while there are any, they drive the pose
  IkTool ik;               // right-drag inverse kinematics, pins and joint limits
  PlayMode play;           // key 6: a motion-matching character steered by the keyboard or a gamepad
  RetargetPanel retarget;  // a clip file played on the character through the humanoid maps
  CapturePanel capture;    // a video beside the character, captured onto the timeline
  // Bumped whenever the character drawn may have changed (a file opened, play mode's character): the
  // renderer uploads the one shown again.
  int character_generation = 0;
  int selected_joint = 0;
  Playback playback;
  bool bind_pose = false;
  DrawSettings draw;
  OrbitCamera camera;
  bool frame_camera = false;  // frame the character at the next frame, when the viewport size is known
  bool follow = true;         // the camera keeps its offset from the root as the character walks
  Eigen::Vector3f follow_offset = Eigen::Vector3f::Zero();
  bool antialias = true;  // 4x multisampling; off by default on Mesa's CPU rasterisers (llvmpipe)
  Viewport scene;         // where the scene is drawn, in window coordinates: right of the panel

  // GUI
  bool show_gui = true;
  bool show_help = false;
  bool show_browser = false;
  std::string path_field;                   // what the File panel's path field holds
  std::optional<std::string> open_request;  // a file to open before the next frame (GUI, drop, command line)
  std::string error;                        // why the last open failed, shown until the next one
  std::vector<std::string> recent;          // most recent first
  std::filesystem::path browser_folder;
  std::vector<FolderEntry> browser_entries;  // browser_folder's, listed when it changes
  std::filesystem::path browser_listed;
  Timings timings;
  bool quit = false;
};

}  // namespace marionette::app
