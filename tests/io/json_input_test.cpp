// escape_bytes / unescape_bytes: any bytes through a JSON string and back.
#include "marionette/io/json_input.hpp"

#include <random>
#include <string>

#include <gtest/gtest.h>

namespace marionette {
namespace {

TEST(EscapeBytes, LeavesUtf8WithoutBackslashesAlone) {
  for (const std::string text : {"", "Hips", "Kn\xC3\xA9" "e", "\xE2\x82\xAC \xF0\x9F\x98\x80", "a\"b/c"})
    EXPECT_EQ(escape_bytes(text), text);
}

TEST(EscapeBytes, WritesStrayBytesAndBackslashes) {
  EXPECT_EQ(escape_bytes("Kn\xE9" "e"), "Kn\\xE9e");
  EXPECT_EQ(escape_bytes("a\\b"), "a\\\\b");
  EXPECT_EQ(escape_bytes("\xC3"), "\\xC3");                      // a lead byte at the end
  EXPECT_EQ(escape_bytes("\xC0\xAF"), "\\xC0\\xAF");             // overlong "/"
  EXPECT_EQ(escape_bytes("\xED\xA0\x80"), "\\xED\\xA0\\x80");    // a surrogate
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

}  // namespace
}  // namespace marionette
