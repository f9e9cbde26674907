#include "marionette/media/drawing.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace marionette {
namespace {

constexpr Rgb kRed{255, 0, 0};

RgbImage black(int width, int height) {
  return {width, height, std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height * 3, 0)};
}
bool is(const RgbImage& image, int x, int y, Rgb c) {
  const std::uint8_t* p = image.at(x, y);
  return p[0] == c.r && p[1] == c.g && p[2] == c.b;
}
int count_set(const RgbImage& image) {
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += !is(image, x, y, Rgb{});
  return n;
}
// How far a pixel's centre is from the segment a-b.
double distance(int x, int y, Eigen::Vector2d a, Eigen::Vector2d b) {
  const Eigen::Vector2d p(x + 0.5, y + 0.5), d = b - a;
  const double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

// Every pixel whose centre is within thickness / 2 of the segment is set, and no other (those within a hair
// of the edge may go either way).
void expect_capsule(Eigen::Vector2f a, Eigen::Vector2f b, float thickness) {
  RgbImage image = black(64, 48);
  draw_line(image, a, b, thickness, kRed);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const double d = distance(x, y, a.cast<double>(), b.cast<double>()) - 0.5 * thickness;
      if (d < -1e-4) {
        EXPECT_TRUE(is(image, x, y, kRed)) << x << "," << y;
      } else if (d > 1e-4) {
        EXPECT_TRUE(is(image, x, y, Rgb{})) << x << "," << y;
      }
    }
}

TEST(Drawing, DrawsAOnePixelLineAlongItsRow) {
  RgbImage image = black(16, 10);
  draw_line(image, {2.5f, 5.5f}, {8.5f, 5.5f}, 1.0f, kRed);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) EXPECT_EQ(is(image, x, y, kRed), y == 5 && x >= 2 && x <= 8) << x << "," << y;
}

TEST(Drawing, SetsThePixelsALinePassesAndNoOthers) {
  expect_capsule({3.2f, 4.7f}, {50.1f, 40.3f}, 1.0f);
  expect_capsule({10.0f, 40.0f}, {55.5f, 2.25f}, 3.5f);
  expect_capsule({30.0f, 2.0f}, {30.0f, 45.0f}, 2.0f);   // vertical
  expect_capsule({20.0f, 20.0f}, {20.0f, 20.0f}, 9.0f);  // a point: a disc
}

TEST(Drawing, ClipsAtTheBorder) {
  // Lines that leave the image on every side.
  expect_capsule({-100.0f, -50.0f}, {300.0f, 200.0f}, 2.0f);
  expect_capsule({-5.0f, 47.5f}, {70.0f, 47.5f}, 3.0f);
  RgbImage image = black(20, 10);
  draw_line(image, {-30.0f, -30.0f}, {-5.0f, 50.0f}, 4.0f, kRed);  // wholly outside
  fill_circle(image, {25.0f, 5.0f}, 4.0f, kRed);
  EXPECT_EQ(count_set(image), 0);
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  draw_line(image, {nan, 1.0f}, {5.0f, 5.0f}, 2.0f, kRed);
  draw_line(image, {1.0f, 1.0f}, {inf, 5.0f}, 2.0f, kRed);
  draw_line(image, {1e30f, -1e30f}, {-1e30f, 1e30f}, 2.0f, kRed);  // across, from far away
  EXPECT_GT(count_set(image), 0);
  EXPECT_LT(count_set(image), 60);
  fill_circle(image, {0.0f, 0.0f}, 2.0f, Rgb{1, 2, 3});
  EXPECT_TRUE(is(image, 0, 0, Rgb{1, 2, 3}));
}

TEST(Drawing, DrawsLandmarksBySideAboveTheThreshold) {
  LandmarkFrame frame;
  const auto put = [&](BodyLandmark l, float x, float y, float visibility) {
    frame.image[static_cast<std::size_t>(l)] = {x, y, 0.0f, visibility};
  };
  put(BodyLandmark::left_shoulder, 60, 20, 0.9f);
  put(BodyLandmark::left_elbow, 60, 60, 0.9f);
  put(BodyLandmark::right_shoulder, 20, 20, 0.9f);
  put(BodyLandmark::right_elbow, 20, 60, 0.9f);
  put(BodyLandmark::right_wrist, 20, 90, 0.2f);  // below the threshold: neither it nor its connection
  RgbImage image = black(100, 100);
  const LandmarkStyle style;
  draw_landmarks(image, frame, style);
  EXPECT_TRUE(is(image, 60, 40, style.left));    // the left upper arm
  EXPECT_TRUE(is(image, 20, 40, style.right));   // the right one
  EXPECT_TRUE(is(image, 40, 20, style.centre));  // shoulder to shoulder
  EXPECT_TRUE(is(image, 20, 75, Rgb{}));
  EXPECT_TRUE(is(image, 20, 90, Rgb{}));
  EXPECT_TRUE(is(image, 90, 90, Rgb{}));
  EXPECT_TRUE(is(image, 0, 0, Rgb{}));  // landmarks at (0, 0) with visibility 0
}

TEST(Drawing, DrawsBonesToTheirParents) {
  RgbImage image = black(50, 50);
  const std::vector<Eigen::Vector2f> points = {{10, 10}, {10, 40}, {40, 40}};
  const std::vector<int> parents = {-1, 0, 1};
  draw_bones(image, points, parents, kRed, 1.0f, 2.0f);
  EXPECT_TRUE(is(image, 10, 25, kRed));
  EXPECT_TRUE(is(image, 25, 40, kRed));
  EXPECT_TRUE(is(image, 25, 25, Rgb{}));  // no bone from the root to the last point
  const std::vector<int> wrong = {-1, 0, 3};
  EXPECT_THROW(draw_bones(image, points, wrong, kRed), std::invalid_argument);
  EXPECT_THROW(draw_bones(image, points, std::vector<int>{-1}, kRed), std::invalid_argument);
}

}  // namespace
}  // namespace marionette
