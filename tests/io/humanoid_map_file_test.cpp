// Humanoid map files on the built-in character's skeleton: the round trip, and every error naming its line
// and column.
#include <string>

#include <gtest/gtest.h>

#include "marionette/character/builtin.hpp"
#include "marionette/io/humanoid_map_file.hpp"
#include "marionette/io/input_error.hpp"

namespace marionette {
namespace {

const Skeleton& skeleton() {
  static const Skeleton s = builtin_character().skeleton;
  return s;
}

std::string error_of(std::string_view text) {
  try {
    parse_humanoid_map(skeleton(), text, "walk.map.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(HumanoidMapFile, RoundTripsTheDetectedMap) {
  const HumanoidMap map = detect_humanoid_map(skeleton(), rest_pose(skeleton())).map;
  const std::string text = format_humanoid_map(skeleton(), map);
  EXPECT_NE(text.find("\"spine\": [\n      \"Spine\",\n      \"Spine1\",\n      \"Spine2\"\n    ]"), std::string::npos)
      << text;
  EXPECT_NE(text.find("\"left_upper_arm\": \"LeftArm\""), std::string::npos) << text;
  EXPECT_EQ(parse_humanoid_map(skeleton(), text, "x.json").roles, map.roles);
}

TEST(HumanoidMapFile, ChainsTakeOneNameAndRolesMayBeNull) {
  const HumanoidMap map = parse_humanoid_map(
      skeleton(), R"({"roles": {"hips": "Hips", "spine": "Spine2", "neck": null, "head": "Head"}})", "x.json");
  EXPECT_EQ(map.joint(HumanoidRole::Spine), *skeleton().find("Spine2"));
  EXPECT_FALSE(map.has(HumanoidRole::Neck));
  EXPECT_EQ(map.missing_core_roles().size(), 4u);  // the legs
}

TEST(HumanoidMapFile, OtherTopLevelFieldsAreSkipped) {
  const HumanoidMap map = parse_humanoid_map(
      skeleton(), R"({"notes": ["a", {"b": [1, "c"]}], "roles": {"head": "Head"}, "unfilled": "x", "n": 3})", "x.json");
  EXPECT_EQ(map.joint(HumanoidRole::Head), *skeleton().find("Head"));
  EXPECT_EQ(error_of(R"({"notes": [{"x": "y"}], "roles": {"head": "Tail"}})"),
            "walk.map.json:1:43: expected the name of a joint of the skeleton, found \"Tail\"");
}

TEST(HumanoidMapFile, ErrorsNameTheLineAndColumnOfTheWrongToken) {
  EXPECT_EQ(error_of("{\"roles\": {\n  \"hips\": \"Hips\",\n  \"tail\": \"Spine\"}}"),
            "walk.map.json:3:3: expected a role (hips, spine, neck, head, left_shoulder, left_upper_arm, left_forearm, "
            "left_hand, right_shoulder, right_upper_arm, right_forearm, right_hand, left_upper_leg, left_lower_leg, "
            "left_foot, left_toes, right_upper_leg, right_lower_leg, right_foot, right_toes), found \"tail\"");
  EXPECT_EQ(error_of("{\"roles\": {\n  \"hips\": \"Pelvis\"}}"),
            "walk.map.json:2:11: expected the name of a joint of the skeleton, found \"Pelvis\"");
  EXPECT_EQ(error_of("{\"roles\": {\"hips\": \"Hips\", \"spine\": [\"Spine\", \"Hips\"]}}"),
            "walk.map.json:1:47: expected a joint in no other role (it is hips), found \"Hips\"");
  EXPECT_EQ(error_of("{\"roles\": {\"hips\": \"Hips\", \"hips\": \"Spine\"}}"),
            "walk.map.json:1:28: expected a role not given before, found \"hips\"");
  EXPECT_EQ(error_of("{\"roles\": {\"head\": [\"Head\"]}}"),
            "walk.map.json:1:20: expected a joint name or null, found an array");
  EXPECT_EQ(error_of("{\"roles\": {\"spine\": [\"Spine\", 7]}}"),
            "walk.map.json:1:31: expected a joint name, found 7 (number)");
  EXPECT_EQ(error_of("{\"roles\": {\"hips\": 3.5}}"),
            "walk.map.json:1:20: expected a joint name or null, found 3.5 (number)");
  EXPECT_EQ(error_of("  [1]"), "walk.map.json:1:3: expected an object {\"roles\": {...}}, found an array");
  EXPECT_EQ(error_of("{\"roles\": 5}"), "walk.map.json:1:11: expected an object of roles, found 5 (number)");
  EXPECT_NE(error_of("{\"roles\": {\"hips\": \"Hips\",}}").find("walk.map.json:1:"), std::string::npos);
  EXPECT_EQ(error_of("{\"roles\": {\"spine\": [[\"Spine\"]]}}"),
            "walk.map.json:1:22: expected a joint name, found an array");
}

}  // namespace
}  // namespace marionette
