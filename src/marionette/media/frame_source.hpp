#pragma once
// Where `marionette capture` reads its frames from: a video file, a single image, or a folder of images
// (sorted by name), each giving RGB frames with their times.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>

#include "marionette/media/video_reader.hpp"

namespace marionette {

struct FrameSourceOptions {
  double image_fps = 30.0;   // the frame rate of a folder of images (and a single image's, for its sequence)
  VideoReaderOptions video;  // scaling and threads for a video; images are given at their own size
};

struct FrameSourceInfo {
  enum class Kind { video, image, image_folder };
  Kind kind = Kind::video;
  int width = 0, height = 0;                // every frame's size
  int source_width = 0, source_height = 0;  // the input's own (a video's before scaling)
  double fps = 0;                           // a video's (0 where it does not say), else image_fps
  std::optional<std::int64_t> frame_count;  // exact for images, the container's word for a video
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual const FrameSourceInfo& info() const = 0;
  // The next frame; false after the last. InputError for a frame that does not read (a damaged image, one of
  // another size than the folder's first, damaged video data).
  virtual bool next(VideoFrame& frame) = 0;
};

// A folder: its .jpg, .jpeg, .png and .bmp files (InputError where there are none); a file with one of those
// extensions: that image; any other file: a video. std::invalid_argument for image_fps not above 0.
std::unique_ptr<FrameSource> open_frame_source(const std::filesystem::path& path,
                                               const FrameSourceOptions& options = {});

}  // namespace marionette
