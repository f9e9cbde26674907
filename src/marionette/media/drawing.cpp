#include "marionette/media/drawing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace marionette {
namespace {

using L = BodyLandmark;

struct Interval {
  double low = std::numeric_limits<double>::infinity(), high = -std::numeric_limits<double>::infinity();
  bool empty() const { return !(low <= high); }
  void cover(const Interval& other) {
    if (other.empty()) return;
    low = std::min(low, other.low);
    high = std::max(high, other.high);
  }
};

// The x with min <= slope * x + offset <= max.
Interval solve(double slope, double offset, double min, double max) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (slope == 0) return offset >= min && offset <= max ? Interval{-kInf, kInf} : Interval{};
  const double a = (min - offset) / slope, b = (max - offset) / slope;
  return {std::min(a, b), std::max(a, b)};
}

// Every pixel whose centre lies within `r` of the segment a-b: row by row, the capsule's span on the row (a
// convex shape meets a line in one interval: the union of its two end discs' and its middle band's).
void fill_capsule(RgbImage& image, Eigen::Vector2d a, Eigen::Vector2d b, double r, Rgb colour) {
  if (!a.allFinite() || !b.allFinite() || !(r > 0) || image.width < 1 || image.height < 1) return;
  const double top = std::min(a.y(), b.y()) - r, bottom = std::max(a.y(), b.y()) + r;
  // Clamped before the casts: a point far off the image must not overflow an int.
  const int row0 = static_cast<int>(std::ceil(std::clamp(top - 0.5, -1.0, double(image.height))));
  const int row1 = static_cast<int>(std::floor(std::clamp(bottom - 0.5, -1.0, double(image.height))));
  const Eigen::Vector2d d = b - a;
  const double length2 = d.squaredNorm(), length = std::sqrt(length2);
  for (int row = std::max(row0, 0); row <= std::min(row1, image.height - 1); ++row) {
    const double y = row + 0.5;
    Interval span;
    for (const Eigen::Vector2d& p : {a, b}) {
      const double dy = y - p.y();
      if (std::abs(dy) > r) continue;
      const double half = std::sqrt(r * r - dy * dy);
      span.cover({p.x() - half, p.x() + half});
    }
    if (length2 > 0) {
      // Along the segment: 0 <= (q - a).d <= |d|^2; across it: |(q - a) x d| <= r |d|, for q = (x, y).
      const Interval along = solve(d.x(), (y - a.y()) * d.y() - a.x() * d.x(), 0, length2);
      const Interval across = solve(d.y(), -a.x() * d.y() - (y - a.y()) * d.x(), -r * length, r * length);
      span.cover({std::max(along.low, across.low), std::min(along.high, across.high)});
    }
    if (span.empty()) continue;
    const int col0 = static_cast<int>(std::ceil(std::clamp(span.low - 0.5, -1.0, double(image.width))));
    const int col1 = static_cast<int>(std::floor(std::clamp(span.high - 0.5, -1.0, double(image.width))));
    for (int col = std::max(col0, 0); col <= std::min(col1, image.width - 1); ++col) {
      std::uint8_t* p = image.at(col, row);
      p[0] = colour.r, p[1] = colour.g, p[2] = colour.b;
    }
  }
}

// -1 left, 1 right, 0 neither (the nose).
int side(L landmark) {
  const int i = static_cast<int>(landmark);
  if (i == 0) return 0;
  if (i <= 10) return (i <= 3 || i == 7 || i == 9) ? -1 : 1;  // the face: 1-3, 7 and 9 are left
  return i % 2 == 1 ? -1 : 1;                                 // from the shoulders down, odd is left
}

}  // namespace

const std::array<std::pair<BodyLandmark, BodyLandmark>, 35> kPoseConnections = {{
    {L::nose, L::left_eye_inner},          {L::left_eye_inner, L::left_eye},      {L::left_eye, L::left_eye_outer},
    {L::left_eye_outer, L::left_ear},      {L::nose, L::right_eye_inner},         {L::right_eye_inner, L::right_eye},
    {L::right_eye, L::right_eye_outer},    {L::right_eye_outer, L::right_ear},    {L::mouth_left, L::mouth_right},
    {L::left_shoulder, L::right_shoulder}, {L::left_shoulder, L::left_elbow},     {L::left_elbow, L::left_wrist},
    {L::left_wrist, L::left_pinky},        {L::left_wrist, L::left_index},        {L::left_wrist, L::left_thumb},
    {L::left_pinky, L::left_index},        {L::right_shoulder, L::right_elbow},   {L::right_elbow, L::right_wrist},
    {L::right_wrist, L::right_pinky},      {L::right_wrist, L::right_index},      {L::right_wrist, L::right_thumb},
    {L::right_pinky, L::right_index},      {L::left_shoulder, L::left_hip},       {L::right_shoulder, L::right_hip},
    {L::left_hip, L::right_hip},           {L::left_hip, L::left_knee},           {L::right_hip, L::right_knee},
    {L::left_knee, L::left_ankle},         {L::right_knee, L::right_ankle},       {L::left_ankle, L::left_heel},
    {L::right_ankle, L::right_heel},       {L::left_heel, L::left_foot_index},    {L::right_heel, L::right_foot_index},
    {L::left_ankle, L::left_foot_index},   {L::right_ankle, L::right_foot_index},
}};

void draw_line(RgbImage& image, const Eigen::Vector2f& a, const Eigen::Vector2f& b, float thickness, Rgb colour) {
  fill_capsule(image, a.cast<double>(), b.cast<double>(), 0.5 * thickness, colour);
}

void fill_circle(RgbImage& image, const Eigen::Vector2f& centre, float radius, Rgb colour) {
  fill_capsule(image, centre.cast<double>(), centre.cast<double>(), radius, colour);
}

void draw_landmarks(RgbImage& image, const LandmarkFrame& frame, const LandmarkStyle& style) {
  const auto visible = [&](L l) {
    return frame.image[static_cast<std::size_t>(l)].visibility >= style.visibility_threshold;
  };
  const auto point = [&](L l) {
    const ImageLandmark& p = frame.image[static_cast<std::size_t>(l)];
    return Eigen::Vector2f(p.x, p.y);
  };
  const auto colour_of = [&](int s) { return s < 0 ? style.left : s > 0 ? style.right : style.centre; };
  for (const auto& [a, b] : kPoseConnections) {
    if (!visible(a) || !visible(b)) continue;
    const int sa = side(a), sb = side(b);
    // Both on one side, or one on a side and the other the nose: that side; else across the body.
    const int s = sa == sb ? sa : (sa == 0 ? sb : (sb == 0 ? sa : 0));
    draw_line(image, point(a), point(b), style.thickness, colour_of(s));
  }
  for (int i = 0; i < kBodyLandmarkCount; ++i) {
    const auto l = static_cast<L>(i);
    if (visible(l)) fill_circle(image, point(l), style.radius, colour_of(side(l)));
  }
}

void draw_bones(RgbImage& image, std::span<const Eigen::Vector2f> points, std::span<const int> parents, Rgb colour,
                float thickness, float radius) {
  if (points.size() != parents.size()) throw std::invalid_argument("draw_bones: a parent for each point");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int parent = parents[i];
    if (parent < -1 || parent >= static_cast<int>(points.size()))
      throw std::invalid_argument("draw_bones: a parent out of range");
    if (parent >= 0) draw_line(image, points[static_cast<std::size_t>(parent)], points[i], thickness, colour);
  }
  for (const Eigen::Vector2f& p : points) fill_circle(image, p, radius, colour);
}

}  // namespace marionette
