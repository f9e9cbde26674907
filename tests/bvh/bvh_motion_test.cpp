// bvh_motion, the fast path for motion rows: find_rows against a plain scan, parse_rows (each row parser this
// CPU runs: portable, SSE4.1, AVX2, AVX-512) against std::from_chars, bit for bit, on exact-size buffers so
// AddressSanitizer sees any overread.
#include "marionette/bvh/bvh_motion.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "marionette/platform/simd_target.hpp"

namespace marionette {
namespace {

std::vector<bvh_motion::RowParser> row_parsers() {
  std::vector<bvh_motion::RowParser> parsers;
  for (const auto p : {bvh_motion::RowParser::Portable, bvh_motion::RowParser::Sse41, bvh_motion::RowParser::Avx2,
                       bvh_motion::RowParser::Avx512})
    if (bvh_motion::supported(p)) parsers.push_back(p);
  return parsers;
}

bool is_break(char c) { return c == '\n' || c == '\r'; }
bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; }

bvh_motion::Rows naive_rows(std::string_view text, std::size_t max_rows, std::size_t& after) {
  bvh_motion::Rows rows;
  std::size_t i = 0;
  while (rows.begin.size() < max_rows) {
    while (i < text.size() && (is_blank(text[i]) || is_break(text[i]))) ++i;
    if (i == text.size()) break;
    std::size_t e = i;
    while (e < text.size() && !is_break(text[e])) ++e;
    rows.begin.push_back(static_cast<std::uint32_t>(i));
    rows.end.push_back(static_cast<std::uint32_t>(e));
    i = e;
  }
  after = i;
  return rows;
}

// What parse_rows must do: true when every row is exactly `width` finite numbers that from_chars reads whole
// (no leading '+'), separated by blanks; the values are from_chars's.
bool naive_parse(std::string_view text, const bvh_motion::Rows& rows, std::size_t width, std::vector<double>& out) {
  out.clear();
  for (std::size_t r = 0; r < rows.begin.size(); ++r) {
    std::size_t i = rows.begin[r];
    const std::size_t e = rows.end[r];
    for (std::size_t c = 0; c < width; ++c) {
      while (i < e && is_blank(text[i])) ++i;
      std::size_t j = i;
      while (j < e && !is_blank(text[j])) ++j;
      if (i == j || text[i] == '+') return false;
      double v = 0;
      const auto [stop, ec] = std::from_chars(text.data() + i, text.data() + j, v);
      if (ec != std::errc() || stop != text.data() + j || !std::isfinite(v)) return false;
      out.push_back(v);
      i = j;
    }
    while (i < e && is_blank(text[i])) ++i;
    if (i != e) return false;
  }
  return true;
}

// Every row parser this CPU runs against naive_parse on the rows of `s`, in a buffer of exactly its size.
// Returns the first disagreement, or "" where they all agree; `accepted`: whether the text is well formed.
std::string compare_parsers(const std::string& s, std::size_t row_count, std::size_t width, bool& accepted) {
  const std::vector<char> text(s.begin(), s.end());
  const std::string_view view(text.data(), text.size());
  bvh_motion::Rows rows;
  bvh_motion::find_rows(view, row_count, rows);
  std::vector<double> expected;
  accepted = naive_parse(view, rows, width, expected);
  for (const auto parser : row_parsers()) {
    const std::string which = fmt::format("parser {}", static_cast<int>(parser));
    std::vector<double> got(rows.begin.size() * width, -12345.0);
    if (bvh_motion::parse_rows(view, rows, width, got.data(), parser) != accepted)
      return which + (accepted ? " declined" : " accepted");
    if (!accepted) continue;
    for (std::size_t i = 0; i < got.size(); ++i)
      if (std::bit_cast<std::uint64_t>(got[i]) != std::bit_cast<std::uint64_t>(expected[i]))
        return fmt::format("{}: value {} is {} for {}", which, i, got[i], expected[i]);
  }
  return "";
}

std::string digits(std::mt19937_64& rng, int n) {  // n random decimal digits
  std::string s;
  for (int k = 0; k < n; ++k) s += static_cast<char>('0' + rng() % 10);
  return s;
}

std::string random_number(std::mt19937_64& rng) {
  std::string s = rng() % 2 ? "-" : "";
  switch (rng() % 8) {
    case 0: return s + digits(rng, 1 + static_cast<int>(rng() % 17));  // integers
    case 1: return s + digits(rng, static_cast<int>(rng() % 9)) + "." + digits(rng, static_cast<int>(rng() % 9));
    case 2: {  // 13 to 17 digits in all: either side of the 15-digit fast path
      const int total = 13 + static_cast<int>(rng() % 5);
      const int point = static_cast<int>(rng() % (total + 1));
      return s + digits(rng, point) + "." + digits(rng, total - point);
    }
    case 3:
      return s + digits(rng, 1 + static_cast<int>(rng() % 4)) + "e" + std::to_string(static_cast<int>(rng() % 60) - 30);
    case 4: return s + "0.0000";
    case 5: return s + "." + digits(rng, 1 + static_cast<int>(rng() % 15));
    case 6: return s + digits(rng, 1 + static_cast<int>(rng() % 3)) + ".";
    default: return fmt::format("{}", std::bit_cast<double>(rng() & 0xbfffffffffffffffULL));
  }
}

std::string random_bad_token(std::mt19937_64& rng) {
  const char* bad[] = {"+1", "x", "nan", "-inf", "1.2.3", "--1", "1e", "1e400", "0x1", "1,5", ".", "-", "1e+", "5\x01"};
  return bad[rng() % (sizeof bad / sizeof bad[0])];
}

// The row parser follows the SIMD target in force: each target's own where the CPU has it.
TEST(BvhMotion, TheBestRowParserIsTheTargets) {
  using bvh_motion::RowParser;
  const auto expected = [](SimdTarget target) {
    switch (target) {
      case SimdTarget::Scalar: return RowParser::Portable;
      case SimdTarget::Sse4: return RowParser::Sse41;
      case SimdTarget::Avx2: return RowParser::Avx2;
      case SimdTarget::Avx512: return bvh_motion::supported(RowParser::Avx512) ? RowParser::Avx512 : RowParser::Avx2;
    }
    return RowParser::Portable;
  };
  for (const SimdTarget target : supported_simd_targets()) {
    set_simd_target(target);
    EXPECT_EQ(bvh_motion::best_row_parser(), expected(target)) << simd_target_name(target);
    EXPECT_TRUE(bvh_motion::supported(bvh_motion::best_row_parser()));
  }
  set_simd_target(SimdTarget::Avx512);
}

TEST(BvhMotion, FindRowsMatchesAPlainScan) {
  std::mt19937_64 rng(8);
  const char* pieces[] = {"1", "-2.5", " ", "\t", "\f", "\v", "\n", "\r\n", "\r", "\n\n", "xyz"};
  for (int trial = 0; trial < 3000; ++trial) {
    std::string s;
    const int n = static_cast<int>(rng() % 80);
    for (int i = 0; i < n; ++i) s += rng() % 8 ? pieces[rng() % 11] : std::string(rng() % 90, 'x');  // long lines too
    const std::vector<char> text(s.begin(), s.end());
    const std::string_view view(text.data(), text.size());
    for (const std::size_t max_rows : {std::size_t{0}, std::size_t{1}, std::size_t{3}, std::size_t{1000}}) {
      std::size_t expected_after = 0;
      const bvh_motion::Rows expected = naive_rows(view, max_rows, expected_after);
      for (const auto parser : row_parsers()) {
        bvh_motion::Rows rows;
        const std::size_t after = bvh_motion::find_rows(view, max_rows, rows, parser);
        ASSERT_EQ(rows.begin, expected.begin) << trial;
        ASSERT_EQ(rows.end, expected.end) << trial;
        ASSERT_EQ(after, expected_after) << trial;
      }
    }
  }
}

TEST(BvhMotion, ParseRowsMatchesFromChars) {
  std::mt19937_64 rng(9);
  const char* blanks[] = {" ", "  ", "\t", " \t", "\f", "\v"};
  const char* breaks[] = {"\n", "\r\n", "\r", "\n \n"};
  int accepted = 0, declined = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::size_t width = 1 + rng() % 9;
    const std::size_t row_count = rng() % 12;
    const bool spoil = rng() % 3 == 0;
    std::string s;
    for (std::size_t r = 0; r < row_count; ++r) {
      if (rng() % 4 == 0) s += blanks[rng() % 6];
      std::size_t values = width;
      if (spoil && rng() % 4 == 0) values += rng() % 2 ? 1 : -1;  // a row one value long or short
      for (std::size_t c = 0; c < values; ++c) {
        if (c > 0) s += blanks[rng() % 6];
        s += spoil && rng() % 16 == 0 ? random_bad_token(rng) : random_number(rng);
      }
      if (rng() % 4 == 0) s += blanks[rng() % 6];
      if (r + 1 < row_count || rng() % 2) s += breaks[rng() % 4];
    }
    bool ok = false;
    ASSERT_EQ(compare_parsers(s, row_count, width, ok), "") << trial << ": \"" << s << "\"";
    ++(ok ? accepted : declined);
  }
  EXPECT_GT(accepted, 1000);
  EXPECT_GT(declined, 500);
}

// Motion as files hold it: long rows of short decimals, so that the vector paths read most groups of numbers
// themselves, with some long numbers, exponents and (in spoilt texts) bad tokens mixed in.
TEST(BvhMotion, LongRowsMatchFromChars) {
  std::mt19937_64 rng(11);
  int accepted = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t width = 1 + rng() % 70, row_count = 1 + rng() % 40;
    const bool spoil = trial % 3 == 0;
    std::string s;
    for (std::size_t r = 0; r < row_count; ++r) {
      for (std::size_t c = 0; c < width; ++c) {
        if (c > 0) s += rng() % 8 ? " " : "\t  ";
        std::string number = rng() % 2 ? "-" : "";
        switch (rng() % 16) {
          case 0: number += digits(rng, 1 + static_cast<int>(rng() % 12)); break;
          case 1: number = random_number(rng); break;  // signed already
          case 2: number += "." + digits(rng, 1 + static_cast<int>(rng() % 7)); break;
          default:
            number += digits(rng, 1 + static_cast<int>(rng() % 3)) + "." + digits(rng, static_cast<int>(rng() % 7));
        }
        if (spoil && rng() % 200 == 0) number = random_bad_token(rng);
        s += number;
      }
      s += rng() % 2 ? "\r\n" : "\n";
    }
    if (trial % 2) s += std::string(rng() % 300, ' ');  // room after the last rows, or none
    bool ok = false;
    ASSERT_EQ(compare_parsers(s, row_count, width, ok), "") << "trial " << trial;
    accepted += ok;
  }
  EXPECT_GT(accepted, 150);  // the unspoilt texts
}

TEST(BvhMotion, EveryDigitCountAtEveryDistanceFromTheEnd) {
  // One row of one number: 1 to 18 digits with the point anywhere, signs, followed by 0 to 40 bytes of
  // blanks, so the number is read both by the 16-byte path and by the one for the end of the buffer.
  std::mt19937_64 rng(10);
  for (int total = 1; total <= 18; ++total)
    for (int point = -1; point <= total; ++point)
      for (int pad = 0; pad <= 40; pad += 3) {
        std::string number = rng() % 2 ? "-" : "";
        for (int k = 0; k < total; ++k) {
          if (k == point) number += '.';
          number += static_cast<char>('0' + rng() % 10);
        }
        if (point == total) number += '.';
        const std::string s = number + std::string(static_cast<std::size_t>(pad), ' ');
        const std::vector<char> text(s.begin(), s.end());
        const std::string_view view(text.data(), text.size());
        bvh_motion::Rows rows;
        bvh_motion::find_rows(view, 1, rows);
        double expected = 0;
        std::from_chars(number.data(), number.data() + number.size(), expected);
        for (const auto parser : row_parsers()) {
          double got = 0;
          ASSERT_TRUE(bvh_motion::parse_rows(view, rows, 1, &got, parser)) << s;
          ASSERT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(expected))
              << "parser " << static_cast<int>(parser) << ": \"" << s << "\"";
        }
      }
}

}  // namespace
}  // namespace marionette
