// The app's timeline without a window: a project opened once (open_document) hands its keys to the timeline,
// which reads nothing again.
#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "app/state.hpp"
#include "app/timeline.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/project/document.hpp"
#include "marionette/project/project.hpp"
#include "support/program.hpp"

namespace marionette::app {
namespace {

KeyedClip two_keys(const Skeleton& s) {
  KeyedClip clip;
  clip.length = 2.0;
  clip.loop = false;  // the app plays in a loop until a project says otherwise
  for (const double time : {0.25, 1.5}) {
    PoseKey key;
    key.time = time;
    key.pose = rest_pose(s);
    clip.keys.push_back(key);
  }
  return clip;
}

// What the app's open_file does with a document.
void open(AppState& state, const std::string& spec, Document document) {
  state.character = std::make_unique<AnimatedCharacter>(std::move(document.character));
  timeline_on_character_changed(state, spec, std::move(document.project));
}

TEST(Timeline, AProjectsKeysComeWithTheDocument) {
  const testing::TempDir dir;
  const std::string spec = (dir / "wave.json").string();
  write_project(spec, "builtin:", builtin_character().skeleton, two_keys(builtin_character().skeleton));
  Document document = open_document(spec);
  // Gone before the timeline sees it: what it shows can only be what open_document read.
  std::filesystem::remove(spec);
  AppState state;
  open(state, spec, std::move(document));
  const Timeline& t = state.timeline;
  EXPECT_FALSE(t.message_is_error) << t.message;
  EXPECT_EQ(t.message, "2 keys from " + spec);
  ASSERT_EQ(t.clip.keys.size(), 2u);
  EXPECT_EQ(t.clip.keys[1].time, 1.5);
  EXPECT_EQ(t.character_spec, "builtin:");
  EXPECT_EQ(t.project_path, spec);
  EXPECT_FALSE(state.playback.loop);
  EXPECT_TRUE(keys_drive_pose(state));
}

TEST(Timeline, ACharacterFileStartsWithoutKeys) {
  AppState state;
  open(state, "builtin:", open_document("builtin:"));
  EXPECT_TRUE(state.timeline.clip.keys.empty());
  EXPECT_EQ(state.timeline.character_spec, "builtin:");
  EXPECT_EQ(state.timeline.project_path, "builtin.keys.json");
  EXPECT_FALSE(keys_drive_pose(state));
}

}  // namespace
}  // namespace marionette::app
