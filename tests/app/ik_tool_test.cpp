// The app's IK tool without a window: picking in depth, a right-drag in the camera plane and along the view,
// pins, and the solved angles landing in the joint overrides.
#include <cmath>

#include <gtest/gtest.h>

#include "app/ik_tool.hpp"
#include "app/state.hpp"
#include "marionette/character/character.hpp"

namespace marionette::app {
namespace {

class IkTool : public ::testing::Test {
 protected:
  void SetUp() override {
    state.character = std::make_unique<AnimatedCharacter>(load_character("builtin:"));
    state.scene = {0, 0, 800, 600};
    state.camera.frame(state.character->framing_bounds().cast<float>(), state.scene.aspect());
    pose();
    ik_on_character_changed(state);
  }
  void pose() { state.character->update({0, 0.3, WrapMode::Loop, false, &state.overrides}); }
  int joint(const char* name) const { return *state.character->skeleton().find(name); }
  Eigen::Vector3d world(int j) const {
    return state.character->normalization() * state.character->model()[static_cast<std::size_t>(j)].translation();
  }
  Eigen::Vector2d screen(const Eigen::Vector3d& p) const {
    const Eigen::Vector4d clip = state.camera.view_projection(state.scene.aspect()).cast<double>() * p.homogeneous();
    return {(clip.x() / clip.w() + 1.0) / 2.0 * state.scene.width,
            (1.0 - clip.y() / clip.w()) / 2.0 * state.scene.height};
  }
  // One frame of the app while dragging: solve, then pose with the overrides.
  void frame() {
    ik_solve_drag(state);
    pose();
  }

  AppState state;
};

TEST_F(IkTool, PicksTheJointUnderTheCursor) {
  const int hand = joint("LeftHand");
  const Eigen::Vector2d at = screen(world(hand));
  EXPECT_EQ(pick_joint_in_depth(state, at.x() + 2.0, at.y() - 1.0), hand);
  EXPECT_EQ(pick_joint_in_depth(state, -500.0, -500.0), -1);
  EXPECT_FALSE(ik_begin_drag(state, -500.0, -500.0));  // nothing there: the right button dollies
}

TEST_F(IkTool, DraggingMovesTheJointToTheCursorInTheCameraPlane) {
  const int hand = joint("LeftHand"), head = joint("Head");
  const Eigen::Vector3d head_before = world(head);
  const Eigen::Vector2d at = screen(world(hand));
  // Pin the head: hover it and press P.
  const Eigen::Vector2d head_at = screen(head_before);
  EXPECT_FALSE(ik_drag_to(state, head_at.x(), head_at.y(), false));
  ik_toggle_pin(state);
  ASSERT_EQ(state.ik.pins, std::vector<int>{head});

  state.ik.chain_length = 5;  // down to Spine1, which moves the head unless it is pinned
  ASSERT_TRUE(ik_begin_drag(state, at.x(), at.y()));
  EXPECT_EQ(state.selected_joint, hand);
  const Eigen::Vector2d goal = at + Eigen::Vector2d(-30.0, -50.0);
  for (int i = 1; i <= 10; ++i) {
    const Eigen::Vector2d p = at + (goal - at) * (i / 10.0);
    EXPECT_TRUE(ik_drag_to(state, p.x(), p.y(), false));
    frame();
  }
  for (int i = 0; i < 5; ++i) frame();
  const double size = state.character->world_bounds().sizes().maxCoeff();
  EXPECT_LT((screen(world(hand)) - goal).norm(), 1.0);
  EXPECT_LT((world(hand) - state.ik.target).norm(), 1e-4 * size);
  EXPECT_LT((world(head) - head_before).norm(), 1e-4 * size);
  EXPECT_FALSE(state.overrides.empty());
  EXPECT_FALSE(state.overrides.contains(hand));  // only its ancestors turn

  // Along the viewing direction: the target moves away from the camera; the hand follows.
  const Eigen::Vector3d eye = state.camera.eye().cast<double>();
  const double depth = (world(hand) - eye).norm();
  EXPECT_TRUE(ik_drag_to(state, goal.x(), goal.y() - 20.0, true));
  for (int i = 0; i < 10; ++i) frame();
  EXPECT_GT((world(hand) - eye).norm(), depth + 1e-3 * size);
  const Eigen::Vector3d before_wheel = state.ik.target;
  EXPECT_TRUE(ik_push(state, 1.0));
  EXPECT_GT((state.ik.target - before_wheel).norm(), 0.0);
  ik_end_drag(state);
  EXPECT_FALSE(ik_push(state, 1.0));  // the wheel dollies again
}

TEST_F(IkTool, ANewCharacterDropsThePins) {
  state.ik.hovered = joint("Head");
  ik_toggle_pin(state);
  EXPECT_EQ(state.ik.pins.size(), 1u);
  ik_toggle_pin(state);
  EXPECT_TRUE(state.ik.pins.empty());
  ik_toggle_pin(state);
  ik_on_character_changed(state);
  EXPECT_TRUE(state.ik.pins.empty());
  EXPECT_EQ(state.ik.limits.joints.size(), static_cast<std::size_t>(state.character->skeleton().joint_count()));
}

}  // namespace
}  // namespace marionette::app
