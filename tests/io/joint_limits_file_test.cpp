// Joint limits as JSON: round trip by joint name, and malformed files as InputError naming the place.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "marionette/character/character.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/joint_limits_file.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;

TEST(JointLimitsFile, RoundTripThroughAFile) {
  const Character c = load_character("builtin:");
  const Skeleton& s = c.skeleton;
  JointLimits limits(s.joint_count());
  const int elbow = *s.find("LeftForeArm");
  limits.joints[static_cast<std::size_t>(elbow)][2] = {true, -150.0, 0.5};
  limits.joints[static_cast<std::size_t>(elbow)][0] = {false, -3.0, 4.0};
  const fs::path dir = fs::temp_directory_path() / ("ik-limits-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / "builtin.limits.json";
  write_joint_limits(path, s, c.layout(), limits);
  const JointLimits back = read_joint_limits(s, c.layout(), path);
  fs::remove_all(dir);
  ASSERT_EQ(back.joints.size(), limits.joints.size());
  for (std::size_t j = 0; j < back.joints.size(); ++j)
    for (std::size_t k = 0; k < 3; ++k) {
      const AxisLimit& a = limits.joints[j][k];
      const AxisLimit& b = back.joints[j][k];
      EXPECT_EQ(a.enabled, b.enabled);
      // Joints without an enabled axis are not written: they come back at the defaults.
      if (j == static_cast<std::size_t>(elbow)) {
        EXPECT_EQ(a.min_degrees, b.min_degrees);
        EXPECT_EQ(a.max_degrees, b.max_degrees);
      }
    }
}

void expect_error(const std::string& text, const std::string& part) {
  const Character c = load_character("builtin:");
  const std::string message =
      testing::input_error_of([&] { parse_joint_limits(c.skeleton, c.layout(), text, "x.limits.json"); });
  EXPECT_NE(message.find(part), std::string::npos) << message;
}

TEST(JointLimitsFile, MalformedFilesAreInputErrors) {
  expect_error("{", "x.limits.json:1:2: expected JSON, found the end of the file");
  expect_error("{\"joints\": {}\n,}", "x.limits.json:2:2: expected JSON, found \"}\"");
  expect_error("[]", "$: expected an object");
  expect_error(R"({"joints": {"Nobody": {"axes": []}}})", "expected a joint of the skeleton");
  expect_error(R"({"joints": {"LeftArm": {"axes": [{}, {}]}}})", "expected an array of 3 axis limits");
  expect_error(R"({"joints": {"LeftArm": {"axes": [{"min": "a"}, {}, {}]}}})", ".axes[0].min: expected a number");
  expect_error(R"({"joints": {"LeftArm": {"axes": [{"min": 5, "max": 1}, {}, {}]}}})", "expected min <= max");
  expect_error(R"({"joints": {"LeftArm": {"order": "XYX", "axes": [{}, {}, {}]}}})", "the joint's Euler order");
  expect_error(R"({"joints": {"LeftArm": {"axes": [{"enabled": 1}, {}, {}]}}})", "expected true or false");
}

TEST(JointLimitsFile, DeeplyNestedFilesAreRefusedBeforeTheyAreParsed) {
  const std::string deep = std::string(50000, '[') + std::string(50000, ']');
  expect_error(R"({"joints": {"LeftArm": )" + deep + "}}",
               "x.limits.json:1:534: expected at most 512 levels of nesting");
}

TEST(JointLimitsFile, PathBesideTheCharacter) {
  EXPECT_EQ(joint_limits_path("/data/walk.bvh"), fs::path("/data/walk.bvh.limits.json"));
  EXPECT_EQ(joint_limits_path("builtin:").filename(), fs::path("builtin.limits.json"));
}

}  // namespace
}  // namespace marionette
