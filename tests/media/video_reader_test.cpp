#include "marionette/media/video_reader.hpp"

#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "marionette/io/file.hpp"
#include "support/input_error.hpp"
#include "support/media_data.hpp"
#include "support/program.hpp"

namespace marionette {
namespace {

using testing::input_error_of;
using testing::media;

// Every frame of the file, or the InputError's message.
std::string read_all(const std::filesystem::path& path, int* frames = nullptr) {
  return input_error_of([&] {
    VideoReader reader(path);
    VideoFrame frame;
    int n = 0;
    while (reader.next(frame)) ++n;
    if (frames) *frames = n;
  });
}

TEST(VideoReader, DecodesTheFirstFramesWithTheirTimes) {
  MARIONETTE_REQUIRE_MEDIA();
  VideoReader reader(media("vtest.avi"));
  const VideoInfo& info = reader.info();
  EXPECT_EQ(info.width, 768);
  EXPECT_EQ(info.height, 576);
  EXPECT_DOUBLE_EQ(info.fps, 10.0);
  ASSERT_TRUE(info.frame_count);
  EXPECT_GT(*info.frame_count, 700);
  ASSERT_TRUE(info.duration);
  EXPECT_NEAR(*info.duration, static_cast<double>(*info.frame_count) / 10.0, 0.2);
  EXPECT_FALSE(info.codec.empty());
  VideoFrame frame;
  double previous = -1;
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(reader.next(frame)) << i;
    EXPECT_EQ(frame.index, i);
    EXPECT_EQ(frame.image.width, 768);
    EXPECT_EQ(frame.image.height, 576);
    ASSERT_EQ(frame.image.pixels.size(), 768u * 576 * 3);
    EXPECT_GT(frame.time, previous);
    EXPECT_NEAR(frame.time, i / 10.0, 1e-9);
    previous = frame.time;
  }
  // A street scene in daylight: neither black nor one colour.
  long sum = 0;
  for (std::uint8_t v : frame.image.pixels) sum += v;
  const double mean = static_cast<double>(sum) / static_cast<double>(frame.image.pixels.size());
  EXPECT_GT(mean, 40);
  EXPECT_LT(mean, 220);
}

TEST(VideoReader, ScalesKeepingTheAspect) {
  MARIONETTE_REQUIRE_MEDIA();
  VideoReaderOptions options;
  options.width = 384;
  options.threads = 1;
  VideoReader reader(media("vtest.avi"), options);
  EXPECT_EQ(reader.output_width(), 384);
  EXPECT_EQ(reader.output_height(), 288);
  VideoFrame frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.image.width, 384);
  EXPECT_EQ(frame.image.height, 288);
  EXPECT_EQ(frame.image.pixels.size(), 384u * 288 * 3);
}

TEST(VideoReader, RefusesCutShortAndDamagedFiles) {
  MARIONETTE_REQUIRE_MEDIA();
  const std::string video = read_file(media("vtest.avi"));
  const testing::TempDir dir;
  const auto file = [&](const std::string& name, std::string_view bytes) {
    write_file_atomically(dir.path() / name, bytes);
    return dir.path() / name;
  };
  // The header alone, then a tenth of the file: either the container will not open or its frames end early.
  for (std::size_t n : {std::size_t{0}, std::size_t{12}, std::size_t{3000}, video.size() / 10}) {
    const std::filesystem::path cut = file(fmt::format("cut{}.avi", n), video.substr(0, n));
    const std::string message = read_all(cut);
    EXPECT_TRUE(message.starts_with(cut.string() + ": expected ")) << n << ": " << message;
  }
  // Cut inside a frame: the decoder conceals what is missing, which is refused.
  const std::filesystem::path tenth = file("tenth.avi", video.substr(0, video.size() / 10));
  EXPECT_EQ(read_all(tenth), tenth.string() +
                                 ": expected video data that decodes, found damaged data in frame 71 "
                                 "(errors FFmpeg had to conceal)");
  // Cut between frames: fewer than the container announced.
  // The AVI's frames are chunks (a fourcc, a 32-bit size, the data padded to even) after "movi".
  std::size_t chunk = video.find("movi") + 4;
  for (int i = 0; i < 5 && chunk + 8 <= video.size(); ++i) {
    std::uint32_t size = 0;
    for (int b = 0; b < 4; ++b) size |= std::uint32_t{static_cast<unsigned char>(video[chunk + 4 + b])} << (8 * b);
    chunk += 8 + size + (size & 1);
  }
  const std::filesystem::path between = file("between.avi", video.substr(0, chunk));
  const std::string message = read_all(between);
  EXPECT_TRUE(message.starts_with(between.string() + ": expected 795 frames (the container's count), found 5: "))
      << message;
  EXPECT_TRUE(message.ends_with(": the file is cut short or damaged")) << message;
  // Bytes flipped inside the frames' data: concealed by the decoder, refused here.
  std::string damaged = video;
  for (std::size_t i = 200000; i < damaged.size(); i += 50000) damaged[i] = static_cast<char>(~damaged[i]);
  const std::filesystem::path flipped_data = file("damaged.avi", damaged);
  EXPECT_TRUE(read_all(flipped_data)
                  .starts_with(flipped_data.string() + ": expected video data that decodes, found "
                                                       "damaged data in frame "))
      << read_all(flipped_data);
  std::mt19937 rng(5);
  std::string garbage(20000, '\0');
  for (char& c : garbage) c = static_cast<char>(rng());
  const std::filesystem::path noise = file("noise.mp4", garbage);
  EXPECT_TRUE(read_all(noise).starts_with(noise.string() + ": expected a video file, found data FFmpeg cannot read ("))
      << read_all(noise);
  std::string flipped = video.substr(0, 100000);
  for (std::size_t i = 0; i < 16; ++i) flipped[i] = static_cast<char>(~flipped[i]);
  const std::filesystem::path bad_header = file("flipped.avi", flipped);
  EXPECT_TRUE(read_all(bad_header).starts_with(bad_header.string() + ": expected ")) << read_all(bad_header);
  EXPECT_TRUE(read_all(dir.path()).starts_with(dir.path().string() + ": expected a file, found a folder"))
      << read_all(dir.path());
}

TEST(VideoReader, RefusesFilesWithoutAVideoStream) {
  // A WAV file: 16-bit mono PCM, 8000 Hz, a tenth of a second of silence.
  std::string wav = "RIFF....WAVEfmt ";
  const auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) wav += static_cast<char>(v >> (8 * i));
  };
  const auto u16 = [&](std::uint16_t v) { wav += static_cast<char>(v & 0xFF), wav += static_cast<char>(v >> 8); };
  u32(16), u16(1), u16(1), u32(8000), u32(16000), u16(2), u16(16);
  wav += "data";
  u32(1600);
  wav += std::string(1600, '\0');
  const std::uint32_t riff = static_cast<std::uint32_t>(wav.size() - 8);
  for (int i = 0; i < 4; ++i) wav[4 + i] = static_cast<char>(riff >> (8 * i));
  const testing::TempDir dir;
  write_file_atomically(dir.path() / "a.wav", wav);
  EXPECT_EQ(read_all(dir.path() / "a.wav"),
            (dir.path() / "a.wav").string() + ": expected a video stream, found none among its 1 streams");
}

}  // namespace
}  // namespace marionette
