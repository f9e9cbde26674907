#pragma once
// For the render and app tests: child processes, temporary folders, PNG comparison, and an OpenGL context
// without a window (tests skip without one, and fail when CI=true, where Mesa's EGL must be there).
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <stb_image.h>

#include "marionette/io/file.hpp"
#include "marionette/render/context.hpp"
#include "marionette/render/offscreen.hpp"
#include "support/program.hpp"
#include "support/shared_data.hpp"

namespace marionette::testing {

inline Image read_png(const std::filesystem::path& path) {
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
  if (data == nullptr) throw std::runtime_error("cannot read PNG " + path.string());
  Image image{w, h, std::vector<std::uint8_t>(data, data + static_cast<std::size_t>(w) * h * 4)};
  stbi_image_free(data);
  return image;
}

// The rectangle of `image` from (x, y), its rows from the top.
inline Image crop(const Image& image, int x, int y, int width, int height) {
  Image out{width, height, {}};
  for (int row = y; row < y + height; ++row) {
    const auto begin = image.rgba.begin() + (static_cast<std::ptrdiff_t>(row) * image.width + x) * 4;
    out.rgba.insert(out.rgba.end(), begin, begin + width * 4);
  }
  return out;
}

// The part of the pixels where some channel differs by more than `threshold` (of 255). Sizes must match.
inline double changed_fraction(const Image& a, const Image& b, int threshold = 24) {
  if (a.width != b.width || a.height != b.height) return 1.0;
  std::size_t changed = 0;
  for (std::size_t p = 0; p < a.rgba.size(); p += 4)
    for (int c = 0; c < 3; ++c)
      if (std::abs(int{a.rgba[p + c]} - int{b.rgba[p + c]}) > threshold) {
        ++changed;
        break;
      }
  return static_cast<double>(changed) / static_cast<double>(a.rgba.size() / 4);
}

// The part of the pixels that are not the colour of the top-left corner (the background).
inline double covered_fraction(const Image& image) {
  Image background = image;
  for (std::size_t p = 0; p < background.rgba.size(); p += 4)
    std::copy(image.rgba.begin(), image.rgba.begin() + 4, background.rgba.begin() + p);
  return changed_fraction(image, background, 8);
}

// One context for the whole test binary; nullptr, with the reason in `why`, where none can be made.
inline HeadlessContext* headless_context(std::string& why) {
  static std::string failure;
  static const std::unique_ptr<HeadlessContext> context = [] {
    try {
      return std::make_unique<HeadlessContext>();
    } catch (const std::exception& e) {
      failure = e.what();
      return std::unique_ptr<HeadlessContext>();
    }
  }();
  why = failure;
  return context.get();
}

}  // namespace marionette::testing

// Skips the test without an OpenGL context (fails in CI, where Mesa's EGL must be installed).
#define MARIONETTE_REQUIRE_GL()                                          \
  do {                                                                   \
    std::string why_no_gl;                                               \
    if (::marionette::testing::headless_context(why_no_gl) == nullptr) { \
      if (::marionette::testing::running_in_ci()) FAIL() << why_no_gl;   \
      GTEST_SKIP() << why_no_gl;                                         \
    }                                                                    \
  } while (0)
