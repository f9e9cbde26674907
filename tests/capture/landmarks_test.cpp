// MediaPipe's landmarks: each one's counterpart on the other side, checked against the names.
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "marionette/capture/landmarks.hpp"

namespace marionette {
namespace {

// "left_eye" <-> "right_eye", "mouth_left" <-> "mouth_right"; a name without a side stays.
std::string other_name(std::string name) {
  for (const auto& [a, b] : {std::pair{"left", "right"}, std::pair{"right", "left"}}) {
    const std::size_t at = name.find(a);
    if (at != std::string::npos) return name.replace(at, std::string(a).size(), b);
  }
  return name;
}

TEST(Landmarks, OtherSideIsTheSameLandmarkOnTheOtherSide) {
  for (int i = 0; i < kBodyLandmarkCount; ++i) {
    const auto l = static_cast<BodyLandmark>(i);
    EXPECT_EQ(body_landmark_name(static_cast<int>(other_side(l))), other_name(std::string(body_landmark_name(i))))
        << body_landmark_name(i);
    EXPECT_EQ(other_side(other_side(l)), l);
  }
}

}  // namespace
}  // namespace marionette
