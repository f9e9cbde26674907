#pragma once
// Video files through FFmpeg (libavformat, libavcodec: software decoding on threads; libswscale to RGB).
// Anything FFmpeg cannot read (no video stream, an unknown format or codec, damaged or cut-short data) is an
// InputError naming the file and FFmpeg's reason; FFmpeg's own log stays quiet.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "marionette/media/image.hpp"

namespace marionette {

struct VideoInfo {
  int width = 0, height = 0;                // the coded frame size (before any scaling)
  double fps = 0;                           // the stream's frame rate as FFmpeg reckons it; 0 where unknown
  std::optional<double> duration;           // seconds, where the container says
  std::optional<std::int64_t> frame_count;  // where the container says
  std::string codec;                        // FFmpeg's name: "mpeg4", "h264", ...
};

struct VideoReaderOptions {
  // The frames' size out; 0 and 0: the video's own; one of them 0: that side from the other and the aspect.
  int width = 0, height = 0;
  int threads = 0;  // decoding threads; 0: FFmpeg's choice for this CPU
};

// A decoded frame and when it is shown.
struct VideoFrame {
  RgbImage image;
  double time = 0;         // seconds from the first frame; never less than the previous frame's
  std::int64_t index = 0;  // 0, 1, 2, ... in the order decoded
};

class VideoReader {
 public:
  explicit VideoReader(const std::filesystem::path& path, const VideoReaderOptions& options = {});
  ~VideoReader();
  VideoReader(VideoReader&&) noexcept;
  VideoReader& operator=(VideoReader&&) noexcept;

  const VideoInfo& info() const;
  int output_width() const;
  int output_height() const;

  // The next frame into `frame` (its buffer reused); false at the end of the video. InputError for data that
  // does not decode or that the decoder had to conceal errors in, and at the end for a file cut short of the
  // frames its container announced.
  bool next(VideoFrame& frame);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace marionette
