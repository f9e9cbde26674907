// escape_bytes / unescape_bytes: any bytes through a JSON string and back; check_json_nesting: the depth guard
// every JSON text passes before it is parsed.
#include "marionette/io/json_input.hpp"

#include <random>
#include <string>

#include <gtest/gtest.h>

#include "marionette/io/input_error.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

TEST(EscapeBytes, LeavesUtf8WithoutBackslashesAlone) {
  for (const std::string text : {"", "Hips",
                                 "Kn\xC3\xA9"
                                 "e",
                                 "\xE2\x82\xAC \xF0\x9F\x98\x80", "a\"b/c"})
    EXPECT_EQ(escape_bytes(text), text);
}

TEST(EscapeBytes, WritesStrayBytesAndBackslashes) {
  EXPECT_EQ(escape_bytes("Kn\xE9"
                         "e"),
            "Kn\\xE9e");
  EXPECT_EQ(escape_bytes("a\\b"), "a\\\\b");
  EXPECT_EQ(escape_bytes("\xC3"), "\\xC3");                             // a lead byte at the end
  EXPECT_EQ(escape_bytes("\xC0\xAF"), "\\xC0\\xAF");                    // overlong "/"
  EXPECT_EQ(escape_bytes("\xED\xA0\x80"), "\\xED\\xA0\\x80");           // a surrogate
  EXPECT_EQ(escape_bytes("\xF4\x90\x80\x80"), "\\xF4\\x90\\x80\\x80");  // past U+10FFFF
  // What comes out is UTF-8 a JSON string takes as it is.
  EXPECT_NO_THROW((void)nlohmann::json(escape_bytes("\xFF\xFE\x80 x \xE9")).dump());
}

TEST(EscapeBytes, RoundTripsAnyBytes) {
  std::mt19937 rng(7);
  for (int n = 0; n < 2000; ++n) {
    std::string bytes(rng() % 12, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() % 4 == 0 ? '\\' : rng() % 256);
    const std::string escaped = escape_bytes(bytes);
    EXPECT_NO_THROW((void)nlohmann::json(escaped).dump());
    EXPECT_EQ(unescape_bytes(escaped), bytes);
  }
}

TEST(UnescapeBytes, RefusesWhatEscapeBytesCannotHaveMade) {
  EXPECT_EQ(unescape_bytes("a\\"), std::nullopt);
  EXPECT_EQ(unescape_bytes("a\\n"), std::nullopt);
  EXPECT_EQ(unescape_bytes("\\xe9"), std::nullopt);  // upper-case hex only
  EXPECT_EQ(unescape_bytes("\\xE"), std::nullopt);
  EXPECT_EQ(unescape_bytes("Hips"), "Hips");
}

std::string nesting_error(const std::string& text) {
  return testing::input_error_of([&] { check_json_nesting(text, "n.json"); });
}

TEST(JsonNesting, TheLimitIsTheDeepestLevelAccepted) {
  const auto nested = [](int levels) { return std::string(levels, '[') + std::string(levels, ']'); };
  EXPECT_EQ(nesting_error(nested(kMaxJsonNesting)), testing::kNoError);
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
  EXPECT_EQ(nesting_error(text), testing::kNoError);
  // A stray closing bracket is the parser's to report, not a reason to count below zero.
  EXPECT_EQ(nesting_error("]]]" + std::string(kMaxJsonNesting, '[')), testing::kNoError);
}

TEST(JsonNesting, EveryParseOfJsonTextIsGuarded) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_EQ(testing::input_error_of([&] { parse_json_text(deep, "p.json"); }),
            "p.json:1:513: expected at most 512 levels of nesting, found more");
}

}  // namespace
}  // namespace marionette
