#include "marionette/media/frame_source.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/media/image_file.hpp"

namespace marionette {
namespace {

// The most images a folder may give.
constexpr std::size_t kMaxFolderImages = 1'000'000;

class VideoSource final : public FrameSource {
 public:
  VideoSource(const std::filesystem::path& path, const VideoReaderOptions& options) : reader_(path, options) {
    info_.kind = FrameSourceInfo::Kind::video;
    info_.width = reader_.output_width();
    info_.height = reader_.output_height();
    info_.source_width = reader_.info().width;
    info_.source_height = reader_.info().height;
    info_.fps = reader_.info().fps;
    info_.frame_count = reader_.info().frame_count;
  }
  const FrameSourceInfo& info() const override { return info_; }
  bool next(VideoFrame& frame) override { return reader_.next(frame); }

 private:
  VideoReader reader_;
  FrameSourceInfo info_;
};

// One image or a folder's: the first is read when opened, for the size.
class ImageSource final : public FrameSource {
 public:
  ImageSource(std::vector<std::filesystem::path> files, FrameSourceInfo::Kind kind, double fps)
      : files_(std::move(files)), first_(read_image(files_.front())) {
    info_.kind = kind;
    info_.width = first_.width;
    info_.height = first_.height;
    info_.source_width = first_.width;
    info_.source_height = first_.height;
    info_.fps = fps;
    info_.frame_count = static_cast<std::int64_t>(files_.size());
  }
  const FrameSourceInfo& info() const override { return info_; }
  bool next(VideoFrame& frame) override {
    if (next_ == files_.size()) return false;
    const std::filesystem::path& file = files_[next_];
    frame.image = next_ == 0 ? std::move(first_) : read_image(file);
    if (frame.image.width != info_.width || frame.image.height != info_.height)
      throw InputError(fmt::format("{}: expected an image of {}x{} (the size of {}), found {}x{}", file.string(),
                                   info_.width, info_.height, files_.front().filename().string(), frame.image.width,
                                   frame.image.height));
    frame.index = static_cast<std::int64_t>(next_);
    frame.time = static_cast<double>(next_) / info_.fps;
    ++next_;
    return true;
  }

 private:
  std::vector<std::filesystem::path> files_;
  RgbImage first_;
  FrameSourceInfo info_;
  std::size_t next_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> open_frame_source(const std::filesystem::path& path, const FrameSourceOptions& options) {
  if (!(options.image_fps > 0 && std::isfinite(options.image_fps)))
    throw std::invalid_argument(fmt::format("open_frame_source: a frame rate of {}", options.image_fps));
  std::error_code error;
  if (!std::filesystem::is_directory(path, error)) {
    if (is_image_path(path))
      return std::make_unique<ImageSource>(std::vector{path}, FrameSourceInfo::Kind::image, options.image_fps);
    return std::make_unique<VideoSource>(path, options.video);
  }
  std::vector<std::filesystem::path> files =
      list_folder(path, is_image_path, kMaxFolderImages, "images", "images (.jpg, .jpeg, .png, .bmp)");
  return std::make_unique<ImageSource>(std::move(files), FrameSourceInfo::Kind::image_folder, options.image_fps);
}

}  // namespace marionette
