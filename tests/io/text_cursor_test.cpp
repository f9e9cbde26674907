// TextCursor: locations over every line-end style, token reading, messages.
#include "marionette/io/text_cursor.hpp"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "marionette/io/input_error.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

TEST(TextCursor, LocationsOverLfCrlfAndCr) {
  TextCursor in("a\nbb\r\nccc\rd \r\r\n\ne", "f");
  EXPECT_EQ(in.word(), "a");
  EXPECT_EQ(in.location().line, 1);
  EXPECT_EQ(in.location().column, 2);
  EXPECT_EQ(in.word(), "bb");
  EXPECT_EQ(in.location().line, 2);
  EXPECT_EQ(in.location().column, 3);
  EXPECT_EQ(in.word(), "ccc");
  EXPECT_EQ(in.location().line, 3);
  EXPECT_EQ(in.word(), "d");
  EXPECT_EQ(in.location().line, 4);
  EXPECT_EQ(in.location().column, 2);
  EXPECT_EQ(in.peek_word(), "e");  // CR, CRLF, LF: three more line ends
  EXPECT_EQ(in.location().line, 7);
  EXPECT_EQ(in.location().column, 1);
  EXPECT_EQ(in.word(), "e");
  EXPECT_TRUE(in.at_end());
  EXPECT_EQ(in.word(), "");
}

TEST(TextCursor, LocationAtAgreesWithTheCursorEverywhere) {
  // Random texts of words, blanks and line ends of all three kinds: location_at(offset) (used for motion
  // rows) must give what the cursor itself tracked on reaching that offset.
  std::mt19937 rng(5);
  const char* pieces[] = {"w", "xyz", " ", "\t", "\n", "\r\n", "\r", "\r\r\n", "\n\r", "\f"};
  for (int trial = 0; trial < 200; ++trial) {
    std::string text;
    for (int i = 0; i < 60; ++i) text += pieces[rng() % 10];
    TextCursor in(text, "f");
    for (;;) {
      in.skip_whitespace();
      const TextLocation a = in.location(), b = in.location_at(in.offset());
      ASSERT_EQ(a.line, b.line) << trial << " at " << in.offset();
      ASSERT_EQ(a.column, b.column) << trial << " at " << in.offset();
      if (in.at_end()) break;
      in.word();
    }
  }
}

TEST(TextCursor, RestOfLineIsTrimmedAndLeavesTheLineEnd) {
  TextCursor in("  Left Arm \t \r\nnext", "f");
  EXPECT_EQ(in.rest_of_line(), "Left Arm");
  EXPECT_TRUE(in.at_line_end());
  EXPECT_FALSE(in.at_end());
  in.skip_line_end();
  EXPECT_EQ(in.location().line, 2);
  EXPECT_EQ(in.rest_of_line(), "next");
  EXPECT_TRUE(in.at_end());
}

TEST(TextCursor, PeekWordDoesNotConsume) {
  TextCursor in("\n\n  OFFSET 1", "f");
  EXPECT_EQ(in.peek_word(), "OFFSET");
  EXPECT_EQ(in.peek_word(), "OFFSET");
  EXPECT_EQ(in.word(), "OFFSET");
  EXPECT_EQ(in.word(), "1");
}

TEST(TextCursor, Numbers) {
  TextCursor in("1 -0 .5 +1.5 1e-05 -2.5E3\n7", "f");
  EXPECT_EQ(in.number(), 1.0);
  EXPECT_TRUE(std::signbit(in.number()));
  EXPECT_EQ(in.number(), 0.5);
  EXPECT_EQ(in.number(), 1.5);
  EXPECT_EQ(in.number(), 1e-05);
  EXPECT_EQ(in.number(), -2500.0);
  EXPECT_EQ(in.number(), 7.0);
}

TEST(TextCursor, NumberErrors) {
  const auto fails = [](std::string_view text) {
    return testing::input_error_of([&] {
      TextCursor in(text, "n.txt");
      in.number("a coordinate");
    });
  };
  EXPECT_EQ(fails("  x"), "n.txt:1:3: expected a coordinate, found \"x\"");
  EXPECT_EQ(fails("1.2.3"), "n.txt:1:1: expected a coordinate, found \"1.2.3\"");
  EXPECT_EQ(fails("+-1"), "n.txt:1:1: expected a coordinate, found \"+-1\"");
  EXPECT_EQ(fails("++1"), "n.txt:1:1: expected a coordinate, found \"++1\"");
  EXPECT_EQ(fails("+"), "n.txt:1:1: expected a coordinate, found \"+\"");
  EXPECT_EQ(fails("1e400"), "n.txt:1:1: expected a coordinate, found \"1e400\"");
  EXPECT_EQ(fails("\n\nnan"), "n.txt:3:1: expected a coordinate (finite), found \"nan\"");
  EXPECT_EQ(fails("-inf"), "n.txt:1:1: expected a coordinate (finite), found \"-inf\"");
  EXPECT_EQ(fails(""), "n.txt:1:1: expected a coordinate, found end of file");
  EXPECT_EQ(fails("   \r\n"), "n.txt:2:1: expected a coordinate, found end of file");
}

TEST(TextCursor, Integers) {
  TextCursor in("0 6 +3 -1 7 2.0 x", "i");
  EXPECT_EQ(in.integer("n", 0, 6), 0);
  EXPECT_EQ(in.integer("n", 0, 6), 6);
  EXPECT_EQ(in.integer("n", 0, 6), 3);
  EXPECT_EQ(testing::input_error_of([&] { in.integer("a count", 0, 6); }), "i:1:8: expected a count, found \"-1\"");
}

TEST(TextCursor, QuoteEscapesAndShortens) {
  EXPECT_EQ(TextCursor::quote("abc"), "\"abc\"");
  EXPECT_EQ(TextCursor::quote("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(TextCursor::quote(std::string_view("\x00\x01\x7f\xff", 4)), "\"\\x00\\x01\\x7f\\xff\"");
  EXPECT_EQ(TextCursor::quote(std::string(40, 'x')), "\"" + std::string(40, 'x') + "\"");
  EXPECT_EQ(TextCursor::quote(std::string(41, 'x')), "\"" + std::string(40, 'x') + "...\"");
}

TEST(TextCursor, DescribeNext) {
  TextCursor in("a  \t\nb c", "f");
  in.word();
  EXPECT_EQ(in.describe_next(), "end of line");
  in.word();
  EXPECT_EQ(in.describe_next(), "\"c\"");
  in.word();
  EXPECT_EQ(in.describe_next(), "end of file");
  EXPECT_EQ(testing::input_error_of([&] { in.fail_expected("\"}\""); }), "f:2:4: expected \"}\", found end of file");
}

TEST(TextCursor, Warning) {
  TextCursor in("x", "w.bvh");
  EXPECT_EQ(in.warning({3, 7}, "something odd"), "w.bvh:3:7: warning: something odd");
}

}  // namespace
}  // namespace marionette
