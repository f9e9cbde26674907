#pragma once
// The immediate-mode GUI (Dear ImGui): each frame reads the state and writes back what the user changed.
#include <string>

#include "app/state.hpp"

namespace marionette::app {

inline constexpr int kPanelWidth = 330;  // the main panel on the left; the scene is drawn right of it

struct GuiContext {
  int width = 0, height = 0;      // the window, in its coordinates
  std::string renderer;           // GL_RENDERER
  double difference_range = 0.0;  // model units shown in full red by the difference shading
};

void draw_gui(AppState& state, const GuiContext& context);

}  // namespace marionette::app
