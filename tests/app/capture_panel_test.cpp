// The Capture panel without a window: a photo opened beside the built-in character, captured on the worker
// thread and fitted onto the timeline; files that cannot be read say why in the panel.
#include <fstream>
#include <memory>

#include <gtest/gtest.h>

#include "app/capture_panel.hpp"
#include "app/state.hpp"
#include "marionette/character/builtin.hpp"
#include "support/media_data.hpp"
#include "support/models.hpp"
#include "support/program.hpp"

namespace marionette::app {
namespace {

void load_builtin(AppState& state) {
  state.character = std::make_unique<AnimatedCharacter>(builtin_character());
  retarget_on_character_changed(state);
}

TEST(CapturePanel, CapturesAPhotoOntoTheTimeline) {
  MARIONETTE_REQUIRE_MODELS();
  MARIONETTE_REQUIRE_MEDIA();
  AppState state;
  load_builtin(state);
  open_capture_video(state, testing::media("messi5.jpg").string());
  ASSERT_TRUE(state.capture.video) << state.capture.error;
  EXPECT_EQ(state.capture.video->frames.size(), 1u);
  EXPECT_EQ(state.capture.video->width, 548);
  EXPECT_LE(state.capture.video->frames[0].width, kCaptureThumbnailWidth);
  state.capture.model = 0;  // lite
  start_capture(state);
  ASSERT_NE(state.capture.work, nullptr);
  wait_for_capture(state);
  EXPECT_EQ(state.capture.work, nullptr);
  EXPECT_TRUE(state.capture.error.empty()) << state.capture.error;
  ASSERT_TRUE(state.capture.landmarks);
  ASSERT_EQ(state.capture.landmarks->frames.size(), 1u);
  EXPECT_TRUE(state.capture.landmarks->frames[0].has_value());
  EXPECT_EQ(state.timeline.clip.keys.size(), 1u);
  EXPECT_EQ(capture_video_frame(state), 0);
}

TEST(CapturePanel, AFileThatDoesNotReadSaysWhy) {
  testing::TempDir dir;
  std::ofstream(dir / "broken.png") << "\x89PNG\r\n\x1a\n cut short";
  AppState state;
  load_builtin(state);
  open_capture_video(state, (dir / "broken.png").string());
  EXPECT_FALSE(state.capture.video);
  EXPECT_NE(state.capture.error.find("broken.png"), std::string::npos) << state.capture.error;
  start_capture(state);  // nothing to capture: nothing starts
  EXPECT_EQ(state.capture.work, nullptr);
}

}  // namespace
}  // namespace marionette::app
