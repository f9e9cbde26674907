#pragma once
// The interactive app: a GLFW window with OpenGL 3.3 core and a Dear ImGui GUI.
#include <stdexcept>
#include <string>
#include <vector>

#include "marionette/render/renderer.hpp"

namespace marionette::app {

struct AppOptions {
  std::string file = "builtin:";
  int width = 1280, height = 800;
  View view = View::Skeleton;
  // > 0: run this many seconds with vsync off, then quit and print the frame rate as JSON on stdout.
  double quit_after = 0.0;
  std::string match;                // a motion database (.mmdb) for play mode, or none
  bool play = false;                // start in play mode (with `match`)
  std::string clip_file;            // a clip file played on `file` through the humanoid maps (the Retarget panel)
  std::vector<std::string> priors;  // pose priors (PRIOR.json) for style IK; the last one is chosen
  std::string video;                // a video for the Capture panel, or none
  bool capture = false;             // capture it at once (with `video`)
};

// No window could be opened: no display, or no OpenGL 3.3 there. The message is one line.
class WindowError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Runs until the window closes. A file that fails to open shows its error in the GUI.
void run_app(const AppOptions& options);

}  // namespace marionette::app
