// The AVX2 path of bvh_motion: the AVX-512 path's design (each number's bytes in a 64-bit lane, the dot
// squeezed out, multiply-adds, one division per lane) with four numbers per vector. AVX2 permutes no bytes
// across the vector, so each lane's 8 bytes come from a scalar load: no gathers, which are slow on AMD cores
// before Zen 4. This unit is compiled for AVX2 and BMI and runs only where the CPU has them (bvh_motion.cpp
// checks); like the other SIMD units it includes no library headers with inline code.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <immintrin.h>

#include "marionette/bvh/bvh_motion_loop.hpp"

namespace marionette::bvh_motion {

const char* parse_number_portable(const char* p, const char* end, double& out);

namespace {

alignas(32) constexpr double kPowersOfTenLow[4] = {1e0, 1e1, 1e2, 1e3};
alignas(32) constexpr double kPowersOfTenHigh[4] = {1e4, 1e5, 1e6, 1e7};

// For each byte value, the positions of its set bits, lowest first.
struct BitPositions {
  alignas(64) std::uint8_t at[256][8];
  constexpr BitPositions() : at{} {
    for (unsigned byte = 0; byte < 256; ++byte)
      for (unsigned bit = 0, k = 0; bit < 8; ++bit)
        if (byte >> bit & 1) at[byte][k++] = static_cast<std::uint8_t>(bit);
  }
};
constexpr BitPositions kBitPositions;

// A row's bytes 32 at a time (mark_numbers in bvh_motion_loop.hpp).
struct Chunk {
  using Mask = std::uint32_t;
  // Blank bytes (space, tab, vertical tab, form feed: a row holds no line breaks), one bit each.
  static Mask blank_bits(const char* at) {
    const __m256i bytes = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(at));
    const __m256i space = _mm256_cmpeq_epi8(bytes, _mm256_set1_epi8(' '));
    const __m256i from_tab = _mm256_sub_epi8(bytes, _mm256_set1_epi8('\t'));  // '\t' 9 to '\f' 12
    const __m256i control = _mm256_cmpeq_epi8(_mm256_min_epu8(from_tab, _mm256_set1_epi8(3)), from_tab);
    return static_cast<Mask>(_mm256_movemask_epi8(_mm256_or_si256(space, control)));
  }
  // Eight bits at a time through a table of their positions, so that no chain of bit clears runs per offset;
  // 8 offsets are stored per byte of the mask whatever its count, 32 at most past the last.
  static std::size_t append_offsets(Mask mask, std::size_t base, std::uint16_t* out) {
    std::size_t count = 0;
    for (unsigned byte = 0; byte < 4; ++byte) {
      const unsigned bits = (mask >> (8 * byte)) & 0xff;
      const __m128i at = _mm_cvtepu8_epi16(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(kBitPositions.at[bits])));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + count),
                       _mm_add_epi16(at, _mm_set1_epi16(static_cast<short>(base + 8 * byte))));
      count += static_cast<std::size_t>(_mm_popcnt_u32(bits));
    }
    return count;
  }
};

// The `n` (1 to 4) numbers that start at row + bounds[2 j] and end at row + bounds[2 j + 1], into out[0, n). A number
// is read by the vector path when it is a plain decimal of at most 8 characters after its sign: m / 10^k, one
// correctly rounded division, as from_chars rounds. Declines groups with anything else.
inline bool parse_group(const char* row, const char* text_end, const std::uint16_t* bounds, unsigned n, double* out) {
  if (text_end - (row + bounds[2 * (n - 1)]) >= 9) {  // 8 bytes past each sign
    std::uint64_t bytes[4];
    long long sign[4];
    for (unsigned j = 0; j < 4; ++j) {
      const char* const p = row + bounds[2 * (j < n ? j : 0)];  // lanes past n repeat the first
      const bool negative = *p == '-';
      std::memcpy(&bytes[j], p + negative, 8);
      sign[j] = -static_cast<long long>(negative);
    }
    const __m256i zero = _mm256_setzero_si256(), one = _mm256_set1_epi64x(1), ones = _mm256_set1_epi64x(-1);
    const __m256i lanes = _mm256_cmpgt_epi64(_mm256_set1_epi64x(n), _mm256_setr_epi64x(0, 1, 2, 3));
    const __m256i chars = _mm256_setr_epi64x(static_cast<long long>(bytes[0]), static_cast<long long>(bytes[1]),
                                             static_cast<long long>(bytes[2]), static_cast<long long>(bytes[3]));
    const __m256i negative = _mm256_setr_epi64x(sign[0], sign[1], sign[2], sign[3]);
    // Lane j: start | end << 16.
    const __m256i bound = _mm256_cvtepu32_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(bounds)));
    const __m256i length = _mm256_add_epi64(
        _mm256_sub_epi64(_mm256_srli_epi64(bound, 16), _mm256_and_si256(bound, _mm256_set1_epi64x(0xffff))), negative);
    // Bytes [0, length) of each lane: the number's.
    const __m256i keep =
        _mm256_srlv_epi64(ones, _mm256_sub_epi64(_mm256_set1_epi64x(64), _mm256_slli_epi64(length, 3)));
    const __m256i digits = _mm256_and_si256(_mm256_sub_epi8(chars, _mm256_set1_epi8('0')), keep);
    const __m256i is_digit = _mm256_cmpeq_epi8(_mm256_min_epu8(digits, _mm256_set1_epi8(9)), digits);
    const __m256i dot = _mm256_and_si256(_mm256_cmpeq_epi8(chars, _mm256_set1_epi8('.')), keep);
    const __m256i dot_bit = _mm256_and_si256(dot, _mm256_set1_epi8(1));
    const __m256i below_dot_bit = _mm256_sub_epi64(dot_bit, one);
    const __m256i before_dot = _mm256_andnot_si256(dot_bit, below_dot_bit);  // all, if none
    const __m256i no_dot = _mm256_cmpeq_epi64(dot_bit, zero);
    const __m256i count = _mm256_add_epi64(length, _mm256_andnot_si256(no_dot, ones));  // digits
    // Every byte a digit or the dot, at most one dot, 1 to 8 characters, at least one digit.
    const __m256i well_formed =
        _mm256_cmpeq_epi64(_mm256_or_si256(_mm256_and_si256(dot_bit, below_dot_bit),
                                           _mm256_xor_si256(_mm256_andnot_si256(is_digit, keep), dot)),
                           zero);
    const __m256i out_of_range = _mm256_or_si256(
        _mm256_cmpgt_epi64(_mm256_sub_epi64(length, one), _mm256_set1_epi64x(7)), _mm256_cmpeq_epi64(count, zero));
    if (_mm256_testc_si256(_mm256_andnot_si256(out_of_range, well_formed), lanes)) {
      // The dot squeezed out, the last digit moved to the lane's top byte.
      const __m256i packed = _mm256_or_si256(_mm256_and_si256(before_dot, digits),
                                             _mm256_andnot_si256(before_dot, _mm256_srli_epi64(digits, 8)));
      const __m256i aligned =
          _mm256_sllv_epi64(packed, _mm256_sub_epi64(_mm256_set1_epi64x(64), _mm256_slli_epi64(count, 3)));
      const __m256i pairs = _mm256_maddubs_epi16(aligned, _mm256_set1_epi16(0x010A));  // 10 a + b
      const __m256i quads = _mm256_madd_epi16(pairs, _mm256_set1_epi32(0x00010064));   // 100 a + b
      const __m256i mantissa = _mm256_add_epi64(_mm256_mul_epu32(quads, _mm256_set1_epi64x(10000)),
                                                _mm256_srli_epi64(quads, 32));  // 10^4 a + b, below 10^8
      // Digits after the dot: the digits less those before it (a byte each in before_dot).
      const __m256i dot_at = _mm256_sad_epu8(_mm256_and_si256(before_dot, _mm256_set1_epi8(1)), zero);
      const __m256i fraction = _mm256_andnot_si256(no_dot, _mm256_sub_epi64(count, dot_at));
      // 10^fraction: the two 32-bit halves of each double picked from one of two tables of four.
      const __m256i twice = _mm256_slli_epi64(fraction, 1);
      const __m256i index = _mm256_add_epi32(_mm256_or_si256(twice, _mm256_slli_epi64(twice, 32)),
                                             _mm256_setr_epi32(0, 1, 0, 1, 0, 1, 0, 1));
      const auto table = [&](const double* powers) {
        return _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(_mm256_load_pd(powers)), index));
      };
      const __m256d scale = _mm256_blendv_pd(table(kPowersOfTenLow), table(kPowersOfTenHigh),
                                             _mm256_castsi256_pd(_mm256_cmpgt_epi64(fraction, _mm256_set1_epi64x(3))));
      const __m128i low_halves =
          _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(mantissa, _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6)));
      __m256d value = _mm256_div_pd(_mm256_cvtepi32_pd(low_halves), scale);
      value = _mm256_xor_pd(value, _mm256_and_pd(_mm256_castsi256_pd(negative), _mm256_set1_pd(-0.0)));
      if (n == 4)
        _mm256_storeu_pd(out, value);
      else
        _mm256_maskstore_pd(out, lanes, value);
      return true;
    }
  }
  return false;
}

}  // namespace

// The first line break at or after `from`, or `size`.
std::size_t find_line_break_avx2(const char* text, std::size_t from, std::size_t size) {
  std::size_t i = from;
  for (; i + 32 <= size; i += 32) {
    const __m256i bytes = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(text + i));
    const auto breaks = static_cast<std::uint32_t>(_mm256_movemask_epi8(_mm256_or_si256(
        _mm256_cmpeq_epi8(bytes, _mm256_set1_epi8('\n')), _mm256_cmpeq_epi8(bytes, _mm256_set1_epi8('\r')))));
    if (breaks != 0) return i + _tzcnt_u32(breaks);
  }
  while (i < size && text[i] != '\n' && text[i] != '\r') ++i;
  return i;
}

bool parse_rows_avx2(const char* text, std::size_t size, const std::uint32_t* begin, const std::uint32_t* end,
                     std::size_t rows, std::size_t width, double* values, std::uint16_t* bounds) {
  return parse_rows_in_groups<4>(text, size, begin, end, rows, width, values, bounds, mark_numbers<Chunk>, parse_group,
                                 parse_number_portable);
}

}  // namespace marionette::bvh_motion
