#pragma once
// Rendering without a window: a multisampled framebuffer, read back as an RGBA image, written as PNG.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "marionette/render/gl.hpp"

namespace marionette {

// 8-bit RGBA, rows from the top.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
};

class OffscreenTarget {
 public:
  // Up to `samples` samples per pixel, as many as the driver allows; 0 for none.
  OffscreenTarget(int width, int height, int samples = 4);
  int width() const { return width_; }
  int height() const { return height_; }
  // Makes it the draw framebuffer.
  void bind() const;
  // Resolves the samples and reads the pixels; waits for the GPU.
  Image read() const;
  // Resolves the samples into `destination` of the default framebuffer (a window).
  void resolve_to_window(const Viewport& destination) const;

 private:
  int width_, height_;
  gl::Framebuffer multisampled_, resolved_;
  gl::Renderbuffer colour_, depth_, resolved_colour_;
};

// PNG through media/image_file (stb_image_write), atomically. Throws OutputError.
void write_png(const std::filesystem::path& path, const Image& image);

}  // namespace marionette
