// The Retarget panel without a window: a Bandai walk opened onto the built-in character plays on it live,
// through the humanoid maps; a role given another joint changes the pose at once; the map saves as the
// character's preset and is read back when the character is opened again; files that cannot play say why.
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "app/retarget_panel.hpp"
#include "app/state.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/io/humanoid_map_file.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "support/program.hpp"
#include "support/shared_data.hpp"

namespace marionette::app {
namespace {

using R = HumanoidRole;

const char* const kBandaiWalk = "bvh/bandai-locomotion/dataset-2_walk_normal_001.bvh";

// The built-in character loaded as the app loads it, with the config folder (where its preset goes) in `dir`.
void load_builtin(AppState& state, const testing::TempDir& dir) {
  ::setenv("XDG_CONFIG_HOME", dir.path().c_str(), 1);
  state.character = std::make_unique<AnimatedCharacter>(builtin_character());
  retarget_on_character_changed(state);
}

std::vector<Transform> model_at(AppState& state, double time) {
  state.playback.time = time;
  const Pose* pose = retarget_pose(state);
  EXPECT_NE(pose, nullptr);
  const Skeleton& s = state.character->skeleton();
  std::vector<Transform> model(static_cast<std::size_t>(s.joint_count()));
  if (pose != nullptr) LocalToModelJob{&s, pose, Transform::Identity(), model}.run();
  return model;
}

TEST(RetargetPanel, AClipFilePlaysOnTheCharacterThroughTheMaps) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::TempDir dir;
  AppState state;
  load_builtin(state, dir);
  EXPECT_FALSE(retarget_playing(state));
  EXPECT_EQ(retarget_pose(state), nullptr);
  open_retarget_clip(state, testing::shared_data(kBandaiWalk).string());
  ASSERT_TRUE(retarget_playing(state)) << state.retarget.error;
  EXPECT_NEAR(retarget_duration(state), state.retarget.source->clips.front().duration(), 1e-12);
  EXPECT_NEAR(playback_duration(state), retarget_duration(state), 1e-12);

  // The built-in character walks: its hips travel about as far, in leg lengths, as Bandai's over 2 s.
  const int hips = *state.character->skeleton().find("Hips");
  const std::vector<Transform> start = model_at(state, 0.0), later = model_at(state, 2.0);
  Eigen::Vector3d moved = later[hips].translation() - start[hips].translation();
  moved.y() = 0.0;
  EXPECT_GT(moved.norm(), 0.8 * state.retarget.rig->target_leg_length) << moved.transpose();

  // Drawn through the character: the pose request carries the retargeted pose.
  state.character->update({0, 2.0, WrapMode::Clamp, false, nullptr, nullptr, retarget_pose(state)});
  EXPECT_LT((state.character->model()[hips].translation() - later[hips].translation()).norm(), 1e-9);
}

TEST(RetargetPanel, ARoleGivenAnotherJointChangesThePoseAndTheMapSavesAsThePreset) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::TempDir dir;
  AppState state;
  load_builtin(state, dir);
  open_retarget_clip(state, testing::shared_data(kBandaiWalk).string());
  ASSERT_TRUE(retarget_playing(state)) << state.retarget.error;
  const Skeleton& s = state.character->skeleton();
  const int left_hand = *s.find("LeftHand");
  const Eigen::Vector3d hand_before = model_at(state, 1.0)[left_hand].translation();

  // Unmapping the character's left forearm: the elbow keeps its rest rotation, so the hand moves.
  set_retarget_role(state, R::LeftForearm, -1);
  ASSERT_TRUE(retarget_playing(state)) << state.retarget.error;
  EXPECT_FALSE(state.retarget.to->map.has(R::LeftForearm));
  EXPECT_GT((model_at(state, 1.0)[left_hand].translation() - hand_before).norm(), 1.0);  // centimetres

  // A joint already in another role is refused and the map stays as it was.
  set_retarget_role(state, R::RightHand, left_hand);
  EXPECT_NE(state.retarget.error.find("right_hand"), std::string::npos) << state.retarget.error;
  EXPECT_EQ(state.retarget.to->map.joint(R::RightHand), *s.find("RightHand"));

  // A chain role takes the joints from the role before it down to the one chosen.
  set_retarget_role(state, R::Spine, *s.find("Spine1"));
  EXPECT_EQ(state.retarget.to->map.chain(R::Spine).size(), 2u);
  set_retarget_role(state, R::Spine, *s.find("Spine2"));
  ASSERT_EQ(state.retarget.to->map.chain(R::Spine).size(), 3u);

  // Saved (atomically, as write_humanoid_map does) where the app reads the built-in character's preset.
  save_retarget_map(state);
  const std::filesystem::path preset = humanoid_map_path("builtin:");
  EXPECT_EQ(preset, dir.path() / "marionette" / "builtin.humanoid.json");
  ASSERT_TRUE(std::filesystem::exists(preset)) << state.retarget.message;
  EXPECT_FALSE(read_humanoid_map(s, preset).has(R::LeftForearm));

  // Opening the character again reads it back; the clip file plays on with it. (`s` is gone with the old one.)
  state.character = std::make_unique<AnimatedCharacter>(builtin_character());
  retarget_on_character_changed(state);
  ASSERT_TRUE(retarget_playing(state)) << state.retarget.error;
  EXPECT_EQ(state.retarget.to->preset, preset.string());
  EXPECT_FALSE(state.retarget.to->map.has(R::LeftForearm));
  EXPECT_EQ(state.retarget.to->map.joint(R::LeftUpperArm), *state.character->skeleton().find("LeftArm"));
}

TEST(RetargetPanel, FilesThatCannotPlaySayWhyAndTheCharactersClipPlaysOn) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::TempDir dir;
  AppState state;
  load_builtin(state, dir);
  open_retarget_clip(state, testing::shared_data("skinned/gltf/Fox/Fox.glb").string());
  EXPECT_FALSE(retarget_playing(state));
  EXPECT_EQ(retarget_pose(state), nullptr);
  EXPECT_NE(state.retarget.error.find("expected a humanoid skeleton, found no left_upper_leg"), std::string::npos)
      << state.retarget.error;
  open_retarget_clip(state, (dir / "missing.bvh").string());
  EXPECT_FALSE(retarget_playing(state));
  EXPECT_NE(state.retarget.error.find("missing.bvh"), std::string::npos) << state.retarget.error;
  EXPECT_EQ(state.retarget.source, nullptr);
  EXPECT_NEAR(playback_duration(state), state.character->clip_duration(0), 1e-12);
}

}  // namespace
}  // namespace marionette::app
