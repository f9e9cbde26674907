// The SSE4.1 number parser of bvh_motion. This unit is compiled with -msse4.1 and runs only where the CPU has
// it (bvh_motion.cpp checks); it includes no library headers with inline code, so nothing compiled for SSE4.1
// can be linked into the portable paths.
#include <cstddef>
#include <cstdint>

#include <immintrin.h>

#include "marionette/io/bvh_motion_loop.hpp"

namespace marionette::bvh_motion {

const char* parse_number_portable(const char* p, const char* end, double& out);

namespace {

// For int_digits and count (digits in all) below 16: lane j of the gather takes digit t = j - (16 - count), from
// byte t, or t + 1 past the dot; lanes with t < 0 get 0 (index 0x80).
struct GatherMasks {
  alignas(16) signed char masks[16][16][16];
  constexpr GatherMasks() : masks{} {
    for (int int_digits = 0; int_digits < 16; ++int_digits)
      for (int count = 0; count < 16; ++count)
        for (int j = 0; j < 16; ++j) {
          const int t = j - (16 - count);
          masks[int_digits][count][j] = static_cast<signed char>(t < 0 ? -128 : t + (t >= int_digits));
        }
  }
};
constexpr GatherMasks kGather;

constexpr double kPowersOfTen[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

// A plain decimal of at most 15 digits that ends inside one 16-byte window: the digits are gathered (the dot
// shuffled out) into 16 right-aligned lanes and summed by multiply-adds, then m / 10^k is one correctly rounded
// division, as from_chars would round. Anything else goes to the portable parser.
[[gnu::always_inline]] inline const char* parse_number_sse41(const char* p, const char* end, double& out) {
  const char* const start = p;
  if (end - p >= 32) {
    const bool negative = *p == '-';
    p += negative;
    const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
    const __m128i digits = _mm_sub_epi8(bytes, _mm_set1_epi8('0'));
    const __m128i is_digit = _mm_cmpeq_epi8(_mm_min_epu8(digits, _mm_set1_epi8(9)), digits);
    const auto digit_bits = static_cast<unsigned>(_mm_movemask_epi8(is_digit));
    const auto int_digits = static_cast<unsigned>(__builtin_ctz(~digit_bits));  // 0 to 16
    // Branch-free: dots, signs and digit counts vary from one number to the next.
    const unsigned dot = p[int_digits] == '.';
    const unsigned frac_digits = static_cast<unsigned>(__builtin_ctz(~(digit_bits >> (int_digits + 1)))) * dot;
    const unsigned length = int_digits + dot + frac_digits;
    const unsigned count = int_digits + frac_digits;
    if (length < 16 && count > 0 && (p[length] | 0x20) != 'e') {
      const __m128i source =
          _mm_load_si128(reinterpret_cast<const __m128i*>(kGather.masks[int_digits][count]));
      const __m128i aligned = _mm_shuffle_epi8(digits, source);
      const __m128i pairs = _mm_maddubs_epi16(aligned, _mm_setr_epi8(10, 1, 10, 1, 10, 1, 10, 1, 10, 1, 10, 1, 10, 1, 10, 1));
      const __m128i quads = _mm_madd_epi16(pairs, _mm_setr_epi16(100, 1, 100, 1, 100, 1, 100, 1));
      const __m128i packed = _mm_packus_epi32(quads, quads);
      const __m128i octets = _mm_madd_epi16(packed, _mm_setr_epi16(10000, 1, 10000, 1, 10000, 1, 10000, 1));
      const auto high = static_cast<std::uint32_t>(_mm_cvtsi128_si32(octets));
      const auto low = static_cast<std::uint32_t>(_mm_extract_epi32(octets, 1));
      const __m128d v = _mm_set_sd(static_cast<double>(std::uint64_t{high} * 100000000u + low) / kPowersOfTen[frac_digits]);
      const __m128i sign = _mm_cvtsi64_si128(static_cast<long long>(std::uint64_t{negative} << 63));
      out = _mm_cvtsd_f64(_mm_xor_pd(v, _mm_castsi128_pd(sign)));
      return p + length;
    }
  }
  return parse_number_portable(start, end, out);
}

}  // namespace

bool parse_rows_sse41(const char* text, std::size_t size, const std::uint32_t* begin, const std::uint32_t* end,
                      std::size_t rows, std::size_t width, double* values) {
  return parse_rows_with(text, size, begin, end, rows, width, values, parse_number_sse41);
}

}  // namespace marionette::bvh_motion
