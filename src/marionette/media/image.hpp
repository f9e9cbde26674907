#pragma once
// An 8-bit RGB image in memory: what video decoding and image files give, what the pose estimator reads and
// the overlay draws on. Rows top to bottom, 3 bytes a pixel, no padding.
#include <cstdint>
#include <vector>

namespace marionette {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // width * height * 3

  std::uint8_t* at(int x, int y) { return pixels.data() + (static_cast<std::size_t>(y) * width + x) * 3; }
  const std::uint8_t* at(int x, int y) const { return pixels.data() + (static_cast<std::size_t>(y) * width + x) * 3; }
};

}  // namespace marionette
