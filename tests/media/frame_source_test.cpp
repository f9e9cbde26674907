#include "marionette/media/frame_source.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "marionette/media/image_file.hpp"
#include "support/input_error.hpp"
#include "support/media_data.hpp"
#include "support/program.hpp"

namespace marionette {
namespace {

using testing::input_error_of;
using testing::media;

RgbImage plain(int width, int height, std::uint8_t value) {
  return {width, height, std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height * 3, value)};
}

TEST(FrameSource, ReadsAFolderOfImagesInNameOrder) {
  const testing::TempDir dir;
  // Written out of order; the text file is no frame.
  write_png(dir.path() / "f_0002.png", plain(8, 6, 20));
  write_png(dir.path() / "f_0000.png", plain(8, 6, 0));
  write_png(dir.path() / "f_0001.PNG", plain(8, 6, 10));
  write_file_atomically(dir.path() / "notes.txt", "not a frame");
  FrameSourceOptions options;
  options.image_fps = 5;
  const auto source = open_frame_source(dir.path(), options);
  EXPECT_EQ(source->info().kind, FrameSourceInfo::Kind::image_folder);
  EXPECT_EQ(source->info().width, 8);
  EXPECT_EQ(source->info().height, 6);
  EXPECT_EQ(source->info().fps, 5);
  EXPECT_EQ(source->info().frame_count, 3);
  VideoFrame frame;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(source->next(frame));
    EXPECT_EQ(frame.index, i);
    EXPECT_DOUBLE_EQ(frame.time, i / 5.0);
    EXPECT_EQ(frame.image.pixels.front(), 10 * i);
  }
  EXPECT_FALSE(source->next(frame));
  EXPECT_FALSE(source->next(frame));
}

TEST(FrameSource, RefusesFoldersWithoutImagesOrOfMixedSizes) {
  const testing::TempDir dir;
  EXPECT_EQ(input_error_of([&] { open_frame_source(dir.path()); }),
            dir.path().string() + ": expected images (.jpg, .jpeg, .png, .bmp), found none");
  write_png(dir.path() / "a.png", plain(8, 6, 0));
  write_png(dir.path() / "b.png", plain(6, 8, 0));
  const auto source = open_frame_source(dir.path());
  VideoFrame frame;
  ASSERT_TRUE(source->next(frame));
  EXPECT_EQ(input_error_of([&] { source->next(frame); }),
            (dir.path() / "b.png").string() + ": expected an image of 8x6 (the size of a.png), found 6x8");
  write_file_atomically(dir.path() / "0.jpg", "not a jpeg");
  EXPECT_EQ(
      input_error_of([&] { open_frame_source(dir.path()); }),
      (dir.path() / "0.jpg").string() + ": expected a JPEG, PNG or BMP image, found the bytes 6E 6F 74 20 61 20 6A 70");
  FrameSourceOptions options;
  options.image_fps = 0;
  EXPECT_THROW(open_frame_source(dir.path(), options), std::invalid_argument);
}

TEST(FrameSource, OpensAnImageOrAVideo) {
  MARIONETTE_REQUIRE_MEDIA();
  const auto image = open_frame_source(media("messi5.jpg"));
  EXPECT_EQ(image->info().kind, FrameSourceInfo::Kind::image);
  EXPECT_EQ(image->info().width, 548);
  EXPECT_EQ(image->info().frame_count, 1);
  VideoFrame frame;
  ASSERT_TRUE(image->next(frame));
  EXPECT_EQ(frame.time, 0.0);
  EXPECT_EQ(frame.image.height, 342);
  EXPECT_FALSE(image->next(frame));

  const auto video = open_frame_source(media("vtest.avi"));
  EXPECT_EQ(video->info().kind, FrameSourceInfo::Kind::video);
  EXPECT_EQ(video->info().width, 768);
  EXPECT_EQ(video->info().height, 576);
  EXPECT_EQ(video->info().fps, 10.0);
  EXPECT_EQ(image->info().source_width, 548);
  // Scaled as it is decoded, a video still says its own size.
  FrameSourceOptions half;
  half.video.width = 384;
  const auto scaled = open_frame_source(media("vtest.avi"), half);
  EXPECT_EQ(scaled->info().width, 384);
  EXPECT_EQ(scaled->info().height, 288);
  EXPECT_EQ(scaled->info().source_width, 768);
  EXPECT_EQ(scaled->info().source_height, 576);
  ASSERT_TRUE(video->next(frame));
  ASSERT_TRUE(video->next(frame));
  EXPECT_EQ(frame.index, 1);
  EXPECT_NEAR(frame.time, 0.1, 1e-9);
  EXPECT_TRUE(
      input_error_of([] { open_frame_source("/nonexistent/clip.mp4"); }).starts_with("/nonexistent/clip.mp4: "));
}

}  // namespace
}  // namespace marionette
