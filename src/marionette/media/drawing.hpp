#pragma once
// Overlays on RGB images: lines, discs, MediaPipe's landmark skeleton and a fitted skeleton's bones. Pixel
// (i, j) covers [i, i + 1) x [j, j + 1); a shape sets the pixels whose centres it covers, clipped to the image.
// Points that are not finite draw nothing (a joint behind the camera, say).
#include <array>
#include <cstdint>
#include <span>
#include <utility>

#include <Eigen/Core>

#include "marionette/capture/landmarks.hpp"
#include "marionette/media/image.hpp"

namespace marionette {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

// The segment from `a` to `b` with round ends, `thickness` pixels across.
void draw_line(RgbImage& image, const Eigen::Vector2f& a, const Eigen::Vector2f& b, float thickness, Rgb colour);
void fill_circle(RgbImage& image, const Eigen::Vector2f& centre, float radius, Rgb colour);

// MediaPipe Pose's 35 connections between its 33 landmarks.
extern const std::array<std::pair<BodyLandmark, BodyLandmark>, 35> kPoseConnections;

struct LandmarkStyle {
  Rgb left{255, 138, 0}, right{0, 217, 231}, centre{224, 224, 224};  // the person's left and right
  float visibility_threshold = 0.5f;  // landmarks less visible than this are not drawn, nor their connections
  float thickness = 2.0f, radius = 3.0f;
};
// A connection is the left colour where it joins left landmarks (or a left one and the nose), the right
// colour likewise, the centre colour across the body (shoulders, hips, mouth).
void draw_landmarks(RgbImage& image, const LandmarkFrame& frame, const LandmarkStyle& style = {});

// A bone from each point to its parent's (parent -1: a root), a disc on each point. std::invalid_argument
// where the sizes differ or a parent is out of range.
void draw_bones(RgbImage& image, std::span<const Eigen::Vector2f> points, std::span<const int> parents, Rgb colour,
                float thickness = 2.0f, float radius = 3.0f);

}  // namespace marionette
