// The input scripts of headless motion-matching runs: the fields and their defaults, key_at, the example in
// examples/match, and every error naming its field.
#include <string>

#include <gtest/gtest.h>

#include "marionette/io/match_script_file.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

using testing::input_error_of;

std::string error_of(std::string_view text) {
  return input_error_of([&] { parse_match_script(text, "in.json"); });
}

TEST(MatchScriptFile, ReadsEveryFieldAndTheDefaults) {
  const MatchScript script = parse_match_script(
      R"({"fps": 30, "duration": 5, "keys": [{"t": 0},
          {"t": 2, "stick": [0.6, -0.8], "run": true, "dash": true, "strafe": true, "style": "old"}]})",
      "in.json");
  EXPECT_EQ(script.fps, 30);
  EXPECT_EQ(script.duration, 5);
  ASSERT_EQ(script.keys.size(), 2u);
  const MatchScriptKey& first = script.keys[0];
  EXPECT_EQ(first.time, 0);
  EXPECT_EQ(first.stick, Eigen::Vector2d::Zero());
  EXPECT_FALSE(first.run || first.dash || first.strafe);
  EXPECT_EQ(first.style, "normal");
  const MatchScriptKey& second = script.keys[1];
  EXPECT_EQ(second.time, 2);
  EXPECT_EQ(second.stick, Eigen::Vector2d(0.6, -0.8));
  EXPECT_TRUE(second.run && second.dash && second.strafe);
  EXPECT_EQ(second.style, "old");
  EXPECT_EQ(parse_match_script(R"({"duration": 1, "keys": [{"t": 0}]})", "in.json").fps, 60);
}

TEST(MatchScriptFile, KeyAtIsTheLastKeyStartedAndTheFirstBeforeIt) {
  const MatchScript script =
      parse_match_script(R"({"duration": 9, "keys": [{"t": 1, "style": "a"}, {"t": 3, "style": "b"},
                            {"t": 3, "style": "c"}, {"t": 6, "style": "d"}]})",
                         "in.json");
  EXPECT_EQ(key_at(script, 0).style, "a");
  EXPECT_EQ(key_at(script, 1).style, "a");
  EXPECT_EQ(key_at(script, 2.999).style, "a");
  EXPECT_EQ(key_at(script, 3).style, "c");  // of two keys at one time, the later holds
  EXPECT_EQ(key_at(script, 5).style, "c");
  EXPECT_EQ(key_at(script, 6).style, "d");
  EXPECT_EQ(key_at(script, 100).style, "d");
  EXPECT_THROW(key_at(MatchScript{}, 0), std::invalid_argument);
}

TEST(MatchScriptFile, ReadsTheExample) {
  const MatchScript script = read_match_script(MARIONETTE_TEST_DATA_DIR "/../../examples/match/walk_turn_stop.json");
  EXPECT_EQ(script.duration, 11);
  EXPECT_EQ(key_at(script, 1).stick, Eigen::Vector2d(0, 1));
  EXPECT_EQ(key_at(script, 4).stick, Eigen::Vector2d(1, 0));
  EXPECT_FALSE(key_at(script, 4).run);
  EXPECT_TRUE(key_at(script, 7).run);
  EXPECT_EQ(key_at(script, 10).stick, Eigen::Vector2d::Zero());
}

TEST(MatchScriptFile, ErrorsNameTheField) {
  EXPECT_EQ(error_of("{\"duration\": 1,\n \"keys\": [}"),
            "in.json:2:11: expected JSON, found \"}\" (syntax error while parsing value - unexpected '}'; "
            "expected '[', '{', or a literal)");
  EXPECT_EQ(error_of("[1]"),
            "in.json: $: expected an object {\"fps\": ..., \"duration\": ..., \"keys\": [...]}, found an array of 1");
  EXPECT_EQ(error_of(R"({"duration": 1, "keys": [{"t": 0}], "loop": true})"),
            "in.json: loop: expected one of fps, duration, keys, found \"loop\"");
  EXPECT_EQ(error_of(R"({"keys": [{"t": 0}]})"), "in.json: $: expected a field \"duration\", found none");
  EXPECT_EQ(error_of(R"({"duration": 1})"), "in.json: $: expected a field \"keys\", found none");
  EXPECT_EQ(error_of(R"({"fps": 0, "duration": 1, "keys": [{"t": 0}]})"),
            "in.json: fps: expected a number above 0 and at most 240, found 0 (number)");
  EXPECT_EQ(error_of(R"({"fps": 241, "duration": 1, "keys": [{"t": 0}]})"),
            "in.json: fps: expected a number above 0 and at most 240, found 241 (number)");
  EXPECT_EQ(error_of(R"({"fps": "60", "duration": 1, "keys": [{"t": 0}]})"),
            "in.json: fps: expected a number, found the string \"60\"");
  EXPECT_EQ(error_of(R"({"duration": 3601, "keys": [{"t": 0}]})"),
            "in.json: duration: expected a number above 0 and at most 3600, found 3601 (number)");
  EXPECT_EQ(error_of(R"({"duration": -1, "keys": [{"t": 0}]})"),
            "in.json: duration: expected a number above 0 and at most 3600, found -1 (number)");
  EXPECT_EQ(error_of(R"({"duration": 1, "keys": []})"),
            "in.json: keys: expected an array of 1 to 100000 keys, found an array of 0");
  EXPECT_EQ(error_of(R"({"duration": 1, "keys": {}})"),
            "in.json: keys: expected an array of 1 to 100000 keys, found an object");
  EXPECT_EQ(error_of(R"({"duration": 1, "keys": [3]})"), "in.json: keys[0]: expected an object, found 3 (number)");
  EXPECT_EQ(error_of(R"({"duration": 1, "keys": [{"t": 0}, {"t": 0}, {"t": 1, "jump": true}]})"),
            "in.json: keys[2].jump: expected one of t, stick, run, dash, strafe, style, found \"jump\"");
  EXPECT_EQ(error_of(R"({"duration": 1, "keys": [{"stick": [0, 1]}]})"),
            "in.json: keys[0]: expected a field \"t\", found none");
  EXPECT_EQ(error_of(R"({"duration": 2, "keys": [{"t": 1}, {"t": 0.5}]})"),
            "in.json: keys[1].t: expected a time at least the previous key's, 1, found 0.5 (number)");
  EXPECT_EQ(error_of(R"({"duration": 2, "keys": [{"t": 2.5}]})"),
            "in.json: keys[0].t: expected a time in [0, 2] (the duration), found 2.5 (number)");
  EXPECT_EQ(error_of(R"({"duration": 2, "keys": [{"t": -0.1}]})"),
            "in.json: keys[0].t: expected a time in [0, 2] (the duration), found -0.1 (number)");
  EXPECT_EQ(error_of(R"({"duration": 2, "keys": [{"t": 0}, {"t": 1, "stick": [1]}]})"),
            "in.json: keys[1].stick: expected an array of 2 numbers, found an array of 1");
  EXPECT_EQ(error_of(R"({"duration": 2, "keys": [{"t": 0, "stick": [1, "x"]}]})"),
            "in.json: keys[0].stick[1]: expected a number, found the string \"x\"");
  EXPECT_EQ(error_of(R"({"duration": 2, "keys": [{"t": 0, "stick": [0.8, 0.8]}]})"),
            "in.json: keys[0].stick: expected a direction of length at most 1, found one of length 1.1313708498984762");
  EXPECT_EQ(error_of(R"({"duration": 2, "keys": [{"t": 0, "run": 1}]})"),
            "in.json: keys[0].run: expected true or false, found 1 (number)");
  EXPECT_EQ(error_of(R"({"duration": 2, "keys": [{"t": 0, "style": ""}]})"),
            "in.json: keys[0].style: expected a style name of 1 to 64 bytes, found the string \"\"");
  EXPECT_EQ(error_of(R"({"duration": 2, "keys": [{"t": 0, "style": null}]})"),
            "in.json: keys[0].style: expected a string, found null");
  EXPECT_EQ(error_of(R"({"duration": 2, "keys": [{"t": 0, "style": ")" + std::string(65, 's') + "\"}]}"),
            "in.json: keys[0].style: expected a style name of 1 to 64 bytes, found the string "
            "\"ssssssssssssssssssssssssssssssssssss...");
  EXPECT_EQ(error_of(R"({"duration": 1e999, "keys": []})"),
            "in.json:1:14: expected a number in the range of a double, found \"1e999\"");
}

TEST(MatchScriptFile, AStickOfLengthOneWrittenWithRoundingIsAccepted) {
  const MatchScript script = parse_match_script(
      R"({"duration": 1, "keys": [{"t": 0, "stick": [0.7071067811865476, 0.7071067811865476]}]})", "in.json");
  EXPECT_NEAR(script.keys[0].stick.norm(), 1, 1e-9);
}

}  // namespace
}  // namespace marionette
