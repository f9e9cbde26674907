// Play mode without a window: a small Bandai database, the stick held forward, the camera turned. Whichever
// character is shown (the database's skeleton, the built-in, a glTF humanoid that faces another way in its
// model space), the character walks where the camera looks.
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "app/play_mode.hpp"
#include "app/state.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/io/motion_database_file.hpp"
#include "support/program.hpp"
#include "support/shared_data.hpp"

namespace marionette::app {
namespace {

namespace fs = std::filesystem;

// Walks straight and turning, and a bow to stand in, as `marionette match build` would write them.
fs::path write_small_database(const fs::path& dir) {
  std::vector<std::string> files = {"bvh/bandai-standing/dataset-1_bow_normal_001.bvh"};
  for (const char* gait : {"walk", "walk-turn-left", "walk-turn-right"})
    for (int i = 1; i <= 4; ++i)
      files.push_back(fmt::format("bvh/bandai-locomotion/dataset-2_{}_normal_{:03}.bvh", gait, i));
  std::vector<Character> characters;
  for (const std::string& file : files) characters.push_back(load_character(testing::shared_data(file).string()));
  std::vector<DatabaseClip> clips;
  for (const Character& c : characters)
    clips.push_back({fs::path(c.source).stem().string(), &c.skeleton, &c.clips.front()});
  const fs::path out = dir / "walks.mmdb";
  write_motion_database(out, build_motion_database(clips, {.fps = 60.0, .mirror = true}));
  return out;
}

struct Case {
  PlayCharacter shown;
  std::string file;  // the file open in the window
  float yaw;         // the camera's
};

TEST(PlayMode, TheCharacterWalksWhereTheCameraLooks) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::TempDir dir;
  const fs::path db = write_small_database(dir.path());
  const std::string cesium = testing::shared_data("skinned/gltf/CesiumMan/cesium_man.gltf").string();
  for (const Case& c : {Case{PlayCharacter::Database, "builtin:", 0.0f}, Case{PlayCharacter::Builtin, "builtin:", 1.5f},
                        Case{PlayCharacter::Loaded, cesium, 0.0f}, Case{PlayCharacter::Loaded, cesium, -2.0f}}) {
    SCOPED_TRACE(std::string(play_character_name(c.shown)) + " " + c.file + " yaw " + std::to_string(c.yaw));
    AppState state;
    state.character = std::make_unique<AnimatedCharacter>(load_character(c.file));
    load_play_database(state, db.string());
    ASSERT_TRUE(state.play.database != nullptr) << state.play.error;
    show_play_character(state, c.shown);
    EXPECT_TRUE(state.play.error.empty()) << state.play.error;
    EXPECT_EQ(state.play.shown, c.shown);
    toggle_play_mode(state);
    ASSERT_TRUE(state.play.active);
    state.camera.yaw = c.yaw;

    PlayControls forward;
    forward.move = {0.0, 1.0};
    // A second to turn and set off, then two seconds of walking, measured in the world drawn.
    for (int frame = 0; frame < 60; ++frame) update_play_mode(state, forward, 1.0 / 60.0);
    const Eigen::Vector3d start = play_world_root(state);
    for (int frame = 0; frame < 120; ++frame) update_play_mode(state, forward, 1.0 / 60.0);
    Eigen::Vector3d moved = play_world_root(state) - start;
    moved.y() = 0.0;
    const Eigen::Vector3d looking(-std::sin(c.yaw), 0.0, -std::cos(c.yaw));
    EXPECT_GT(moved.norm(), 1.0) << moved.transpose();
    EXPECT_GT(moved.normalized().dot(looking), 0.9) << moved.transpose() << " vs " << looking.transpose();
    EXPECT_FALSE(state.play.overlay.lines.empty());
    EXPECT_FALSE(state.play.overlay.points.empty());

    // The character drawn is where the matching says: its skeleton's hips above the root.
    AnimatedCharacter& shown = *shown_character(state);
    shown.update(play_pose_request(state));
    const std::span<const Transform> model = shown.model();
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Transform& t : model) centre += shown.normalization() * t.translation();
    centre /= static_cast<double>(model.size());
    const Eigen::Vector3d root = play_world_root(state);
    EXPECT_LT(std::hypot(centre.x() - root.x(), centre.z() - root.z()), 0.5) << centre.transpose();
  }
}

TEST(PlayMode, NewWeightsRebuildTheSearchAndTheCharacterWalksOn) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::TempDir dir;
  AppState state;
  state.character = std::make_unique<AnimatedCharacter>(builtin_character());
  load_play_database(state, write_small_database(dir.path()).string());
  ASSERT_TRUE(state.play.database != nullptr) << state.play.error;
  toggle_play_mode(state);
  PlayControls forward;
  forward.move = {0.0, 1.0};
  for (int frame = 0; frame < 60; ++frame) update_play_mode(state, forward, 1.0 / 60.0);
  const std::vector<float> before = state.play.matching.features;
  const int searches = state.play.state.searches;
  FeatureWeights weights;
  weights[FeatureGroup::TrajectoryPosition] = 3.0;
  set_play_weights(state, weights);
  EXPECT_EQ(state.play.matching.weights.weights, weights.weights);
  EXPECT_EQ(state.play.options.weights.weights, weights.weights);
  EXPECT_NE(state.play.matching.features, before);
  const Eigen::Vector3d start = play_world_root(state);
  for (int frame = 0; frame < 60; ++frame) update_play_mode(state, forward, 1.0 / 60.0);
  EXPECT_GT(state.play.state.searches, searches);
  EXPECT_GT((play_world_root(state) - start).norm(), 0.5);
}

TEST(PlayMode, GamepadSticksTriggersAndButtons) {
  // A pad at rest (triggers read -1) leaves the keyboard's controls as they are.
  GLFWgamepadstate pad{};
  pad.axes[GLFW_GAMEPAD_AXIS_LEFT_TRIGGER] = pad.axes[GLFW_GAMEPAD_AXIS_RIGHT_TRIGGER] = -1.0f;
  pad.axes[GLFW_GAMEPAD_AXIS_LEFT_X] = 0.1f;  // inside the dead zone
  PlayControls keys;
  keys.move = {0.0, 1.0};
  PlayControls c = keys;
  add_gamepad(pad, "pad", c);
  EXPECT_EQ(c.move, keys.move);
  EXPECT_FALSE(c.run || c.strafe || c.dash || c.cycle_style);
  EXPECT_STREQ(c.gamepad, "pad");
  // The left stick pushed up and right (GLFW's y reads down), the right stick left, both triggers, B and Y.
  pad.axes[GLFW_GAMEPAD_AXIS_LEFT_X] = 0.6f;
  pad.axes[GLFW_GAMEPAD_AXIS_LEFT_Y] = -0.8f;
  pad.axes[GLFW_GAMEPAD_AXIS_RIGHT_X] = -1.0f;
  pad.axes[GLFW_GAMEPAD_AXIS_LEFT_TRIGGER] = pad.axes[GLFW_GAMEPAD_AXIS_RIGHT_TRIGGER] = 1.0f;
  pad.buttons[GLFW_GAMEPAD_BUTTON_B] = pad.buttons[GLFW_GAMEPAD_BUTTON_Y] = GLFW_PRESS;
  c = PlayControls{};
  add_gamepad(pad, "pad", c);
  EXPECT_NEAR(c.move.x(), 0.6, 1e-6);
  EXPECT_NEAR(c.move.y(), 0.8, 1e-6);
  EXPECT_LT(c.orbit.x(), -0.99);
  EXPECT_TRUE(c.run && c.strafe && c.dash && c.cycle_style);
  // Half a stick's travel past the dead zone moves at that fraction.
  pad.axes[GLFW_GAMEPAD_AXIS_LEFT_X] = 0.0f;
  pad.axes[GLFW_GAMEPAD_AXIS_LEFT_Y] = -0.575f;
  c = PlayControls{};
  add_gamepad(pad, "pad", c);
  EXPECT_NEAR(c.move.y(), 0.5, 1e-6);
}

TEST(PlayMode, NeedsADatabaseAndSaysWhyOne) {
  AppState state;
  state.character = std::make_unique<AnimatedCharacter>(builtin_character());
  toggle_play_mode(state);
  EXPECT_FALSE(state.play.active);
  EXPECT_NE(state.play.error.find("no motion database"), std::string::npos);
  load_play_database(state, "/nonexistent/walks.mmdb");
  EXPECT_EQ(state.play.database, nullptr);
  EXPECT_NE(state.play.error.find("/nonexistent/walks.mmdb"), std::string::npos) << state.play.error;
}

}  // namespace
}  // namespace marionette::app
