#include "marionette/media/image_file.hpp"

#include <cstdlib>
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

std::string messi() { return read_file(media("messi5.jpg")); }

std::string error_of(const std::string& bytes) {
  return input_error_of([&] { decode_image(bytes, "x.img"); });
}

// A small image with every pixel distinct.
RgbImage gradient(int width, int height) {
  RgbImage image{width, height, std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height * 3)};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = image.at(x, y);
      p[0] = static_cast<std::uint8_t>(x * 7), p[1] = static_cast<std::uint8_t>(y * 11),
      p[2] = static_cast<std::uint8_t>(x ^ y);
    }
  return image;
}

// A 24-bit BMP written by hand: a 54-byte header, then rows bottom up in BGR, each padded to 4 bytes.
std::string bmp_of(const RgbImage& image) {
  const int row = (image.width * 3 + 3) / 4 * 4;
  const auto size = static_cast<std::uint32_t>(54 + row * image.height);
  std::string out;
  const auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out += static_cast<char>(v >> (8 * i));
  };
  const auto u16 = [&](std::uint16_t v) { out += static_cast<char>(v & 0xFF), out += static_cast<char>(v >> 8); };
  out += "BM";
  u32(size), u32(0), u32(54);
  u32(40), u32(static_cast<std::uint32_t>(image.width)), u32(static_cast<std::uint32_t>(image.height));
  u16(1), u16(24), u32(0), u32(size - 54), u32(2835), u32(2835), u32(0), u32(0);
  for (int y = image.height - 1; y >= 0; --y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.at(x, y);
      out += static_cast<char>(p[2]), out += static_cast<char>(p[1]), out += static_cast<char>(p[0]);
    }
    out.append(static_cast<std::size_t>(row - image.width * 3), '\0');
  }
  return out;
}

TEST(ImageFile, ReadsAJpegAsLibjpegDoes) {
  MARIONETTE_REQUIRE_MEDIA();
  const RgbImage image = read_image(media("messi5.jpg"));
  ASSERT_EQ(image.width, 548);
  ASSERT_EQ(image.height, 342);
  ASSERT_EQ(image.pixels.size(), 548u * 342 * 3);
  // libjpeg-turbo's RGB at these pixels; decoders may differ by their rounding of the IDCT and upsampling.
  struct Known {
    int x, y, r, g, b;
  };
  for (const Known k : {Known{0, 0, 44, 43, 39}, Known{274, 171, 43, 74, 199}, Known{100, 300, 99, 148, 43},
                        Known{500, 50, 97, 83, 74}}) {
    const std::uint8_t* p = image.at(k.x, k.y);
    EXPECT_NEAR(p[0], k.r, 3) << k.x << "," << k.y;
    EXPECT_NEAR(p[1], k.g, 3) << k.x << "," << k.y;
    EXPECT_NEAR(p[2], k.b, 3) << k.x << "," << k.y;
  }
}

TEST(ImageFile, RefusesCutShortAndDamagedJpegs) {
  MARIONETTE_REQUIRE_MEDIA();
  const std::string jpeg = messi();
  for (std::size_t n : {std::size_t{3}, std::size_t{100}, std::size_t{2000}, jpeg.size() / 2, jpeg.size() - 2}) {
    const std::string message = error_of(jpeg.substr(0, n));
    EXPECT_TRUE(message == "x.img: expected a whole JPEG image, found a JPEG cut short (no end-of-image marker)" ||
                message.starts_with("x.img: expected a JPEG image, found damaged data ("))
        << n << ": " << message;
  }
  std::string flipped = jpeg;
  flipped[0] = static_cast<char>(~flipped[0]);
  EXPECT_EQ(error_of(flipped), "x.img: expected a JPEG, PNG or BMP image, found the bytes 00 D8 FF E0 00 10 4A 46");
  // The frame header's precision (8 bits) and component count: what stb_image checks.
  const std::size_t sof = jpeg.find("\xFF\xC0");
  ASSERT_NE(sof, std::string::npos);
  flipped = jpeg;
  flipped[sof + 4] = static_cast<char>(~flipped[sof + 4]);
  EXPECT_TRUE(error_of(flipped).starts_with("x.img: expected a JPEG image, found damaged data (")) << error_of(flipped);
  EXPECT_EQ(error_of(""), "x.img: expected a JPEG, PNG or BMP image, found an empty file");
  std::mt19937 rng(3);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(rng());
  garbage[0] = 'G';  // not a signature by chance
  EXPECT_TRUE(error_of(garbage).starts_with("x.img: expected a JPEG, PNG or BMP image, found the bytes 47 "));
}

TEST(ImageFile, WritesPngsThatReadBackExactly) {
  const testing::TempDir dir;
  const RgbImage image = gradient(37, 23);
  write_png(dir.path() / "g.png", image);
  const RgbImage back = read_image(dir.path() / "g.png");
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_EQ(back.pixels, image.pixels);
  const std::string png = read_file(dir.path() / "g.png");
  for (std::size_t n : {std::size_t{8}, std::size_t{40}, png.size() / 2, png.size() - 20})
    EXPECT_TRUE(error_of(png.substr(0, n)).starts_with("x.img: expected a PNG image, found damaged data (")) << n;
  // A header that claims 20000 pixels a side is refused before anything is decoded (stb ignores the CRC).
  std::string huge = png;
  huge[16] = 0, huge[17] = 0, huge[18] = 0x4E, huge[19] = 0x20;
  EXPECT_EQ(error_of(huge),
            "x.img: expected an image of at most 16384 pixels a side and 67108864 in all, found 20000x23");
  EXPECT_THROW(write_png(dir.path() / "missing" / "g.png", image), OutputError);
}

TEST(ImageFile, ReadsBmpsAndRefusesCutShortOnes) {
  const RgbImage image = gradient(10, 6);
  const std::string bmp = bmp_of(image);
  EXPECT_EQ(decode_image(bmp, "x.bmp").pixels, image.pixels);
  EXPECT_EQ(error_of(bmp.substr(0, bmp.size() - 1)),
            fmt::format("x.img: expected a whole BMP image, found a BMP cut short ({} of its {} bytes)", bmp.size() - 1,
                        bmp.size()));
}

TEST(ImageFile, TellsImagePathsByExtension) {
  EXPECT_TRUE(is_image_path("a/b.JPG"));
  EXPECT_TRUE(is_image_path("b.jpeg"));
  EXPECT_TRUE(is_image_path("b.png"));
  EXPECT_TRUE(is_image_path("b.Bmp"));
  EXPECT_FALSE(is_image_path("b.avi"));
  EXPECT_FALSE(is_image_path("png"));
}

}  // namespace
}  // namespace marionette
