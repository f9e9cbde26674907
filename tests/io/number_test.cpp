// parse_number must agree with std::from_chars bit for bit, on its fast path and off it.
#include "marionette/io/number.hpp"

#include <bit>
#include <charconv>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace marionette {
namespace {

// Compares parse_number and from_chars on `text` placed at the start of a buffer of exactly
// text.size() + padding.size() bytes (so AddressSanitizer sees any read past it).
::testing::AssertionResult agrees(const std::string& text, const std::string& padding) {
  std::vector<char> buffer(text.begin(), text.end());
  buffer.insert(buffer.end(), padding.begin(), padding.end());
  std::vector<char> exact(buffer);  // a heap block of exactly this size
  const char* begin = exact.data();
  const char* end = begin + exact.size();
  double expected = -123.0, got = -456.0;
  const auto [stop, ec] = std::from_chars(begin, end, expected);
  const char* const result = parse_number(begin, end, got);
  if (ec != std::errc()) {
    if (result == nullptr) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "\"" << text << "\": from_chars fails, parse_number read " << result - begin
                                         << " bytes";
  }
  if (result != stop)
    return ::testing::AssertionFailure() << "\"" << text << "\" + " << padding.size() << " bytes: from_chars read "
                                         << stop - begin << " bytes, parse_number " << (result ? result - begin : -1);
  if (std::bit_cast<std::uint64_t>(got) != std::bit_cast<std::uint64_t>(expected))
    return ::testing::AssertionFailure() << "\"" << text << "\": " << fmt::format("{} vs {}", got, expected);
  return ::testing::AssertionSuccess();
}

// Paddings: none (number at the very end), short ones (the from_chars path), long ones (the fast path), with
// various bytes right after the number.
const std::vector<std::string>& paddings() {
  static const std::vector<std::string> p = {
      "",
      " ",
      "\n",
      "x",
      "e",
      ".",
      "5",
      " 1.5",
      "\r\n2 3 4",
      std::string(23, ' '),
      std::string(24, ' '),
      std::string(40, ' '),
      " 12.25 -3.5 1e3 0.0001 7\n",
      "\t-0.000001 99999.5 12 13 14 15 16",
      "e+5 and some more text after it",
      ".5 0000000000000000000000000",
      std::string(30, '7'),
  };
  return p;
}

TEST(ParseNumber, EdgeInputs) {
  const std::vector<std::string> inputs = {
      "0",
      "-0",
      "0.0",
      "-0.0",
      "-0.0000",
      "00000",
      "-00000.00000",
      ".0",
      "-.0",
      "0.",
      "-0.",
      ".",
      "-",
      "+1",
      "",
      " 1",
      "1",
      "9",
      "-9",
      ".5",
      "-.5",
      "5.",
      ".0083333",
      "0.0083333",
      "0.0333333",
      "1e-05",
      "1E5",
      "1e",
      "1e+",
      "1e-",
      "-1.5e+2",
      "1.5E-300",
      "1e308",
      "1e309",
      "-1e309",
      "1e-400",
      "5e-324",
      "2.2250738585072014e-308",
      "inf",
      "-inf",
      "nan",
      "infinity",
      "0x10",
      "1.2.3",
      "--1",
      "-+1",
      "1234567",
      "12345678",
      "123456789",
      "1234567.1234567",
      "1234567.12345678",
      "12345678.1234567",
      "9999999.9999999",
      "-9999999.9999999",
      "0.1234567",
      "0.12345678",
      "0000001.0000001",
      "123456789012345678901234567890",
      "0.30000000000000004",
      "179769313486231570000000000000000000000",
      "4.9406564584124654e-324",
      "123.456e7",
      "1.e5",
      "-12.3456",
      "12,5",
      "1_000",
  };
  for (const std::string& in : inputs)
    for (const std::string& pad : paddings()) EXPECT_TRUE(agrees(in, pad));
}

TEST(ParseNumber, EveryDigitCountAndSign) {
  // Integer and fraction parts of 0 to 18 digits, with and without a sign, point or exponent.
  std::mt19937_64 rng(1);
  const auto digits = [&](int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += static_cast<char>('0' + rng() % 10);
    return s;
  };
  for (int int_digits = 0; int_digits <= 18; ++int_digits)
    for (int frac_digits = -1; frac_digits <= 18; ++frac_digits)  // -1: no point
      for (int trial = 0; trial < 6; ++trial) {
        std::string s = trial % 2 ? "-" : "";
        s += digits(int_digits);
        if (frac_digits >= 0) s += "." + digits(frac_digits);
        if (trial >= 4) s += fmt::format("e{}", static_cast<int>(rng() % 40) - 20);
        for (const std::string& pad : paddings()) ASSERT_TRUE(agrees(s, pad));
      }
}

TEST(ParseNumber, RandomDecimalsAndRandomBytes) {
  std::mt19937_64 rng(2);
  const std::string alphabet = "0123456789012345678901234567890123456789.-.-eE+ \n\tx";
  for (int i = 0; i < 200000; ++i) {
    std::string s;
    if (i % 2 == 0) {
      // A plausible motion value: what BVH exporters write.
      const double v = std::ldexp(static_cast<double>(static_cast<std::int64_t>(rng() >> 11) - (1LL << 52)),
                                  static_cast<int>(rng() % 80) - 60);
      const int precision = static_cast<int>(rng() % 12);
      s = rng() % 3 == 0 ? fmt::format("{}", v) : fmt::format("{:.{}f}", v, precision);
    } else {
      const std::size_t n = rng() % 30;
      for (std::size_t k = 0; k < n; ++k) s += alphabet[rng() % alphabet.size()];
    }
    const std::string& pad = paddings()[rng() % paddings().size()];
    ASSERT_TRUE(agrees(s, pad));
  }
}

TEST(ParseNumber, EveryPositionNearTheEndOfABuffer) {
  // A row of numbers in an exact-size buffer, parsed from every offset: the last numbers take the
  // from_chars path, earlier ones the fast path, and no read may pass the end.
  const std::string row = "-12.3456 0.0000 7 .0083333 -0 1e-05 123.5 -9999999.9999999 4";
  const std::vector<char> buffer(row.begin(), row.end());
  for (std::size_t start = 0; start < buffer.size(); ++start) {
    const char* begin = buffer.data() + start;
    const char* end = buffer.data() + buffer.size();
    double expected = 0, got = 0;
    const auto [stop, ec] = std::from_chars(begin, end, expected);
    const char* result = parse_number(begin, end, got);
    if (ec != std::errc()) {
      EXPECT_EQ(result, nullptr) << start;
    } else {
      EXPECT_EQ(result, stop) << start;
      EXPECT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(expected)) << start;
    }
  }
}

TEST(ParseNumber, FastPathValues) {
  // Inputs long enough for the fast path, with values known exactly.
  const std::string pad(32, ' ');
  const auto parse = [&](const std::string& s) {
    const std::string text = s + pad;
    double v = 0;
    const char* end = parse_number(text.data(), text.data() + text.size(), v);
    EXPECT_EQ(end, text.data() + s.size()) << s;
    return v;
  };
  EXPECT_EQ(parse("-12.5"), -12.5);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(parse("-0")), std::bit_cast<std::uint64_t>(-0.0));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(parse("-0.000")), std::bit_cast<std::uint64_t>(-0.0));
  EXPECT_EQ(parse(".0083333"), 0.0083333);
  EXPECT_EQ(parse("1234567.1234567"), 1234567.1234567);
  EXPECT_EQ(parse("7."), 7.0);
}

}  // namespace
}  // namespace marionette
