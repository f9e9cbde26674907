#pragma once
// Decimal numbers at the speed BVH motion needs. Plain decimals of up to 16 digits ("-12.3456", ".0083",
// "-0") take an exact fast path: the digits as one integer m, then m / 10^k, a single correctly rounded
// division. Everything else (exponents, long mantissas, the last bytes of a buffer) goes to std::from_chars.
// Results are bit-identical to std::from_chars either way.
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>

namespace marionette {

namespace detail {

// How many of the 8 bytes at p are ASCII digits, counted from the first.
inline int leading_digits(std::uint64_t bytes) {
  const std::uint64_t low7 = bytes & 0x7f7f7f7f7f7f7f7fULL;
  const std::uint64_t above_nine = low7 + 0x4646464646464646ULL;  // '9' + 0x46 + 1 = 0x80
  const std::uint64_t not_below_zero = (low7 | 0x8080808080808080ULL) - 0x3030303030303030ULL;
  const std::uint64_t non_digit = (above_nine | ~not_below_zero | bytes) & 0x8080808080808080ULL;
  return non_digit == 0 ? 8 : std::countr_zero(non_digit) / 8;
}

// The value of the first `count` (1 to 8) digit bytes.
inline std::uint64_t digits_value(std::uint64_t bytes, int count) {
  std::uint64_t v = bytes - 0x3030303030303030ULL;
  if (count < 8) v <<= 8 * (8 - count);  // leading zeros in the low bytes
  v = v * 10 + (v >> 8);
  v = (((v & 0x000000FF000000FFULL) * (100 + (1000000ULL << 32))) +
       (((v >> 16) & 0x000000FF000000FFULL) * (1 + (10000ULL << 32)))) >>
      32;
  return v;
}

inline constexpr double kPowersOfTen[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8};

}  // namespace detail

// Parses a number at p (no leading '+' or whitespace). Returns the end of the number, or nullptr when p
// holds none. The caller checks what follows.
inline const char* parse_number(const char* p, const char* end, double& out) {
  const char* const start = p;
  if (end - p >= 24) {
    const bool negative = *p == '-';
    p += negative;
    std::uint64_t bytes;
    std::memcpy(&bytes, p, 8);
    const int int_digits = detail::leading_digits(bytes);
    if (int_digits < 8) {
      std::uint64_t mantissa = int_digits ? detail::digits_value(bytes, int_digits) : 0;
      p += int_digits;
      int frac_digits = 0;
      if (*p == '.') {
        std::memcpy(&bytes, p + 1, 8);
        frac_digits = detail::leading_digits(bytes);
        if (frac_digits > 0 && frac_digits < 8) {
          mantissa = mantissa * static_cast<std::uint64_t>(detail::kPowersOfTen[frac_digits]) +
                     detail::digits_value(bytes, frac_digits);
        }
        p += 1 + frac_digits;
      }
      if (int_digits + frac_digits > 0 && frac_digits < 8 && *p != 'e' && *p != 'E') {
        // mantissa < 10^15 < 2^53: exact as a double, so one division rounds correctly.
        const double v = static_cast<double>(mantissa) / detail::kPowersOfTen[frac_digits];
        // The sign as a bit, not a branch: signs in motion data are random and a mispredict costs more
        // than the whole parse.
        out = std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) | (std::uint64_t{negative} << 63));
        return p;
      }
    }
  }
  const auto [stop, ec] = std::from_chars(start, end, out);
  return ec == std::errc() ? stop : nullptr;
}

}  // namespace marionette
