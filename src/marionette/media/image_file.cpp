#include "marionette/media/image_file.hpp"

#include <memory>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"

namespace marionette {
namespace {

enum class ImageKind { jpeg, png, bmp };

std::optional<ImageKind> image_kind(std::string_view b) {
  if (b.size() >= 3 && b.substr(0, 3) == "\xFF\xD8\xFF") return ImageKind::jpeg;
  if (b.size() >= 8 && b.substr(0, 8) == "\x89PNG\r\n\x1A\n") return ImageKind::png;
  if (b.size() >= 2 && b.substr(0, 2) == "BM") return ImageKind::bmp;
  return std::nullopt;
}

const char* kind_name(ImageKind kind) {
  switch (kind) {
    case ImageKind::jpeg: return "JPEG";
    case ImageKind::png: return "PNG";
    case ImageKind::bmp: return "BMP";
  }
  return "";
}

unsigned byte(std::string_view b, std::size_t i) { return static_cast<unsigned char>(b[i]); }

// stb_image decodes a JPEG or BMP whose end is missing as if the rest were zeros: what it cannot see is
// checked here. "" where the file is whole, else what is missing.
std::string missing_end(ImageKind kind, std::string_view b) {
  if (kind == ImageKind::bmp) {
    // The file header's size, where the writer filled it in (0 is allowed).
    const std::size_t declared = b.size() < 6 ? 0 : byte(b, 2) | byte(b, 3) << 8 | byte(b, 4) << 16 | byte(b, 5) << 24;
    return declared > b.size() ? fmt::format("a BMP cut short ({} of its {} bytes)", b.size(), declared) : "";
  }
  if (kind != ImageKind::jpeg) return "";  // a cut-short PNG fails in stb_image's chunk reader
  // Past the segments before the first scan, whose lengths are given, to the scan's end-of-image marker:
  // inside entropy-coded data a 0xFF byte is always followed by 0x00 or a restart marker.
  std::size_t i = 2;
  while (i + 4 <= b.size() && byte(b, i) == 0xFF) {
    const unsigned marker = byte(b, i + 1);
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    const std::size_t length = byte(b, i + 2) << 8 | byte(b, i + 3);
    if (marker == 0xDA) {
      for (std::size_t j = i + 2 + length; j + 1 < b.size(); ++j)
        if (byte(b, j) == 0xFF && byte(b, j + 1) == 0xD9) return "";
      return "a JPEG cut short (no end-of-image marker)";
    }
    i += 2 + length;
  }
  return "";  // no scan found: stb_image says what is wrong
}

std::string first_bytes(std::string_view b) {
  if (b.empty()) return "an empty file";
  std::string hex;
  for (std::size_t i = 0; i < b.size() && i < 8; ++i) hex += fmt::format("{}{:02X}", i ? " " : "", byte(b, i));
  return fmt::format("the bytes {}", hex);
}

}  // namespace

bool is_image_path(const std::filesystem::path& path) {
  const std::string ext = lowercase_extension(path);
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp";
}

RgbImage decode_image(std::string_view bytes, const std::string& name) {
  if (bytes.size() > kMaxImageFileBytes)
    throw InputError(fmt::format("{}: expected an image file of at most {} bytes, found {}", name, kMaxImageFileBytes,
                                 bytes.size()));
  const std::optional<ImageKind> kind = image_kind(bytes);
  if (!kind) throw InputError(fmt::format("{}: expected a JPEG, PNG or BMP image, found {}", name, first_bytes(bytes)));
  if (const std::string missing = missing_end(*kind, bytes); !missing.empty())
    throw InputError(fmt::format("{}: expected a whole {} image, found {}", name, kind_name(*kind), missing));
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int size = static_cast<int>(bytes.size());
  int width = 0, height = 0, channels = 0;
  const auto damaged = [&] {
    return InputError(
        fmt::format("{}: expected a {} image, found damaged data ({})", name, kind_name(*kind), stbi_failure_reason()));
  };
  // The size first, from the header alone: an image too large to decode is refused before it is.
  if (stbi_info_from_memory(data, size, &width, &height, &channels) == 0) throw damaged();
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide ||
      std::int64_t{width} * height > kMaxImagePixels)
    throw InputError(fmt::format("{}: expected an image of at most {} pixels a side and {} in all, found {}x{}", name,
                                 kMaxImageSide, kMaxImagePixels, width, height));
  const std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
      stbi_load_from_memory(data, size, &width, &height, &channels, 3), stbi_image_free);
  if (!pixels) throw damaged();
  RgbImage image{width, height, {}};
  image.pixels.assign(pixels.get(), pixels.get() + static_cast<std::size_t>(width) * height * 3);
  return image;
}

RgbImage read_image(const std::filesystem::path& path) {
  return decode_image(read_file(path, kMaxImageFileBytes), path.string());
}

void write_png(const std::filesystem::path& path, const std::uint8_t* pixels, int width, int height, int channels) {
  std::string png;
  const auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
  };
  if (stbi_write_png_to_func(append, &png, width, height, channels, pixels, width * channels) == 0)
    throw OutputError(fmt::format("{}: could not encode a {}x{} PNG", path.string(), width, height));
  write_file_atomically(path, png);
}

void write_png(const std::filesystem::path& path, const RgbImage& image) {
  if (image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw std::invalid_argument("write_png: the pixels do not match the image's size");
  write_png(path, image.pixels.data(), image.width, image.height, 3);
}

}  // namespace marionette
