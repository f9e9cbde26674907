#include "marionette/io/json_input.hpp"

#include <string>

#include <gtest/gtest.h>

#include "marionette/io/input_error.hpp"

namespace marionette {
namespace {

std::string nesting_error(const std::string& text) {
  try {
    check_json_nesting(text, "n.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonNesting, TheLimitIsTheDeepestLevelAccepted) {
  const auto nested = [](int levels) { return std::string(levels, '[') + std::string(levels, ']'); };
  EXPECT_EQ(nesting_error(nested(kMaxJsonNesting)), "");
  EXPECT_EQ(nesting_error(nested(kMaxJsonNesting + 1)),
            "n.json:1:513: expected at most 512 levels of nesting, found more");
  // Objects count as arrays do; the location is the bracket's, lines counted.
  std::string objects;
  for (int k = 0; k < 600; ++k) objects += k == 300 ? "{\n\"a\":" : "{\"a\":";
  EXPECT_EQ(nesting_error(objects), "n.json:2:1060: expected at most 512 levels of nesting, found more");
}

TEST(JsonNesting, BracketsInStringsAndClosedLevelsDoNotCount) {
  std::string text = "[\"" + std::string(1000, '[') + "\\\"[\", \"\\\\\"";
  for (int k = 0; k < 1000; ++k) text += "[]";
  text += "]";
  EXPECT_EQ(nesting_error(text), "");
  // A stray closing bracket is the parser's to report, not a reason to count below zero.
  EXPECT_EQ(nesting_error("]]]" + std::string(kMaxJsonNesting, '[')), "");
}

TEST(JsonNesting, EveryParseOfJsonTextIsGuarded) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  try {
    parse_json_text(deep, "p.json");
    ADD_FAILURE() << "parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "p.json:1:513: expected at most 512 levels of nesting, found more");
  }
}

}  // namespace
}  // namespace marionette
