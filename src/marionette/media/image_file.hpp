#pragma once
// Image files: JPEG, PNG and BMP read through stb_image (Debian's libstb holds its implementation, as it does
// stb_image_write's), PNG written atomically. A damaged, cut-short or oversized image is an InputError that
// names the file and what is wrong with it.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "marionette/media/image.hpp"

namespace marionette {

// The largest image read: each side, and the pixels in all (64 megapixels, 192 MiB as RGB), and the file.
inline constexpr int kMaxImageSide = 16384;
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{1} << 26;
inline constexpr std::size_t kMaxImageFileBytes = std::size_t{256} << 20;

// ".jpg", ".jpeg", ".png" or ".bmp", in any case: what a folder of frames holds.
bool is_image_path(const std::filesystem::path& path);

// The bytes of a JPEG, PNG or BMP file (told apart by their signatures, not by `name`), as RGB.
RgbImage decode_image(std::string_view bytes, const std::string& name);
RgbImage read_image(const std::filesystem::path& path);

// `pixels` rows top to bottom, `channels` (3: RGB, 4: RGBA) bytes a pixel, no padding. OutputError.
void write_png(const std::filesystem::path& path, const std::uint8_t* pixels, int width, int height, int channels);
void write_png(const std::filesystem::path& path, const RgbImage& image);

}  // namespace marionette
