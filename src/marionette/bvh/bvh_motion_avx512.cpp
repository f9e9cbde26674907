// The AVX-512 path of bvh_motion: eight numbers per vector. This unit is compiled for AVX-512 (F, BW, VL, DQ,
// CD, VBMI, VBMI2) and runs only where the CPU has all of them (bvh_motion.cpp checks); like the SSE4.1 unit it
// includes no library headers with inline code, so nothing compiled for AVX-512 reaches the other paths.
#include <cstddef>
#include <cstdint>

// GCC 12's AVX-512 headers build "undefined" vectors from themselves (__m512i __Y = __Y), which
// -Wmaybe-uninitialized reports wherever they inline.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>

#include "marionette/bvh/bvh_motion_loop.hpp"

namespace marionette::bvh_motion {

const char* parse_number_portable(const char* p, const char* end, double& out);

namespace {

struct Tables {
  alignas(64) std::uint8_t iota[64];      // 0 to 63
  alignas(64) std::uint8_t spread[64];    // byte k of qword j <- byte 2j: the low byte of 16-bit offset j
  alignas(64) std::uint8_t in_qword[64];  // byte k of qword j <- k
  alignas(64) double powers_of_ten[8];    // 1e0 to 1e7
  constexpr Tables() : iota{}, spread{}, in_qword{}, powers_of_ten{1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7} {
    for (int i = 0; i < 64; ++i) {
      iota[i] = static_cast<std::uint8_t>(i);
      spread[i] = static_cast<std::uint8_t>(2 * (i / 8));
      in_qword[i] = static_cast<std::uint8_t>(i % 8);
    }
  }
};
constexpr Tables kTables;

inline __m512i load(const std::uint8_t* table) { return _mm512_load_si512(table); }

// A row's bytes 64 at a time (mark_numbers in bvh_motion_loop.hpp).
struct Chunk {
  using Mask = std::uint64_t;
  // Blank bytes (space, tab, vertical tab, form feed: a row holds no line breaks), one bit each.
  static Mask blank_bits(const char* at) {
    const __m512i bytes = _mm512_loadu_si512(at);
    const __mmask64 space = _mm512_cmpeq_epi8_mask(bytes, _mm512_set1_epi8(' '));
    const __mmask64 control =
        _mm512_cmple_epu8_mask(_mm512_sub_epi8(bytes, _mm512_set1_epi8('\t')), _mm512_set1_epi8(3));  // 9 to 12
    return static_cast<Mask>(space | control);
  }
  // By compression; 64 offsets are stored whatever the count (32 where no more than 32 bits are set).
  static std::size_t append_offsets(Mask mask, std::size_t base, std::uint16_t* out) {
    const __m512i at = _mm512_maskz_compress_epi8(mask, load(kTables.iota));
    const __m512i offset = _mm512_set1_epi16(static_cast<short>(base));
    _mm512_storeu_si512(out, _mm512_add_epi16(_mm512_cvtepu8_epi16(_mm512_castsi512_si256(at)), offset));
    const auto count = static_cast<std::size_t>(__builtin_popcountll(mask));
    if (count > 32)
      _mm512_storeu_si512(out + 32, _mm512_add_epi16(_mm512_cvtepu8_epi16(_mm512_extracti64x4_epi64(at, 1)), offset));
    return count;
  }
};

// The `n` (1 to 8) numbers that start at row + bounds[2 j] and end at row + bounds[2 j + 1], into out[0, n). A number
// is read by the vector path when it is a plain decimal of at most 8 characters after its sign: the digits,
// the dot squeezed out, right-aligned in a 64-bit lane and summed by multiply-adds, then m / 10^k, one
// correctly rounded division, as from_chars rounds. Declines groups with anything else.
inline bool parse_group(const char* row, const char* text_end, const std::uint16_t* bounds, unsigned n, double* out) {
  const char* const window = row + bounds[0];
  const auto lanes = static_cast<__mmask8>((1u << n) - 1);
  if (text_end - window >= 128) {
    const __m256i bound = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(bounds));  // start | end << 16
    const __m128i base = _mm_set1_epi16(static_cast<short>(bounds[0]));
    const __m128i from = _mm_sub_epi16(_mm256_cvtepi32_epi16(_mm256_and_si256(bound, _mm256_set1_epi32(0xffff))), base);
    const __m128i to = _mm_sub_epi16(_mm256_cvtepi32_epi16(_mm256_srli_epi32(bound, 16)), base);
    if (_mm_mask_cmpgt_epu16_mask(lanes, to, _mm_set1_epi16(128)) == 0) {  // all inside the window
      const __m512i low = _mm512_loadu_si512(window), high = _mm512_loadu_si512(window + 64);
      const __m512i one = _mm512_set1_epi64(1);
      // Lane j: the 8 bytes from number j's first, then from past its '-' where it has one.
      __m512i index = _mm512_add_epi8(_mm512_permutexvar_epi8(load(kTables.spread), _mm512_castsi128_si512(from)),
                                      load(kTables.in_qword));
      const __m512i lead = _mm512_and_si512(_mm512_permutex2var_epi8(low, index, high), _mm512_set1_epi64(0xff));
      const __mmask8 negative = _mm512_cmpeq_epi64_mask(lead, _mm512_set1_epi64('-'));
      index = _mm512_mask_add_epi64(index, negative, index, _mm512_set1_epi64(0x0101010101010101));
      const __m512i chars = _mm512_permutex2var_epi8(low, index, high);
      __m512i length = _mm512_cvtepu16_epi64(_mm_sub_epi16(to, from));
      length = _mm512_mask_sub_epi64(length, negative, length, one);
      // Bytes [0, length) of each lane: the number's.
      const __m512i keep = _mm512_srlv_epi64(_mm512_set1_epi64(-1),
                                             _mm512_sub_epi64(_mm512_set1_epi64(64), _mm512_slli_epi64(length, 3)));
      const __mmask64 kept = _mm512_test_epi8_mask(keep, keep);
      const __m512i digits = _mm512_and_si512(_mm512_sub_epi8(chars, _mm512_set1_epi8('0')), keep);
      const __mmask64 non_digit = _mm512_mask_cmpgt_epu8_mask(kept, digits, _mm512_set1_epi8(9));
      const __mmask64 dot = _mm512_mask_cmpeq_epi8_mask(kept, chars, _mm512_set1_epi8('.'));
      const __m512i dot_bit = _mm512_maskz_mov_epi8(dot, _mm512_set1_epi8(1));
      const __m512i before_dot = _mm512_andnot_si512(dot_bit, _mm512_sub_epi64(dot_bit, one));  // all, if none
      const __mmask8 has_dot = _mm512_test_epi64_mask(dot_bit, dot_bit);
      const __m512i count = _mm512_mask_sub_epi64(length, has_dot, length, one);  // digits
      const __mmask8 bad = _mm512_cmpgt_epu64_mask(_mm512_sub_epi64(length, one), _mm512_set1_epi64(7)) |
                           _mm512_test_epi64_mask(dot_bit, _mm512_sub_epi64(dot_bit, one)) |  // two dots
                           _mm512_cmpeq_epi64_mask(count, _mm512_setzero_si512());
      const std::uint64_t lane_bytes = n == 8 ? ~0ull : (1ull << (8 * n)) - 1;
      if ((bad & lanes) == 0 && ((non_digit ^ dot) & lane_bytes) == 0) {
        // The dot squeezed out, the last digit moved to the lane's top byte.
        const __m512i packed = _mm512_ternarylogic_epi64(before_dot, digits, _mm512_srli_epi64(digits, 8), 0xCA);
        const __m512i aligned =
            _mm512_sllv_epi64(packed, _mm512_sub_epi64(_mm512_set1_epi64(64), _mm512_slli_epi64(count, 3)));
        const __m512i pairs = _mm512_maddubs_epi16(aligned, _mm512_set1_epi16(0x010A));  // 10 a + b
        const __m512i quads = _mm512_madd_epi16(pairs, _mm512_set1_epi32(0x00010064));   // 100 a + b
        const __m512i mantissa = _mm512_add_epi64(_mm512_mul_epu32(quads, _mm512_set1_epi64(10000)),
                                                  _mm512_srli_epi64(quads, 32));  // 10^4 a + b
        const __m512i dot_at =
            _mm512_srli_epi64(_mm512_sub_epi64(_mm512_set1_epi64(64), _mm512_lzcnt_epi64(before_dot)), 3);
        const __m512i fraction = _mm512_maskz_sub_epi64(has_dot, _mm512_sub_epi64(length, one), dot_at);
        const __m512d scale = _mm512_permutexvar_pd(fraction, _mm512_load_pd(kTables.powers_of_ten));
        __m512d value = _mm512_div_pd(_mm512_cvtepu64_pd(mantissa), scale);
        value = _mm512_mask_xor_pd(value, negative, value, _mm512_set1_pd(-0.0));
        _mm512_mask_storeu_pd(out, lanes, value);
        return true;
      }
    }
  }
  return false;
}

}  // namespace

// The first line break at or after `from`, or `size`.
std::size_t find_line_break_avx512(const char* text, std::size_t from, std::size_t size) {
  std::size_t i = from;
  for (; i + 64 <= size; i += 64) {
    const __m512i bytes = _mm512_loadu_si512(text + i);
    const std::uint64_t breaks =
        _mm512_cmpeq_epi8_mask(bytes, _mm512_set1_epi8('\n')) | _mm512_cmpeq_epi8_mask(bytes, _mm512_set1_epi8('\r'));
    if (breaks != 0) return i + static_cast<std::size_t>(__builtin_ctzll(breaks));
  }
  while (i < size && text[i] != '\n' && text[i] != '\r') ++i;
  return i;
}

bool parse_rows_avx512(const char* text, std::size_t size, const std::uint32_t* begin, const std::uint32_t* end,
                       std::size_t rows, std::size_t width, double* values, std::uint16_t* bounds) {
  return parse_rows_in_groups<8>(text, size, begin, end, rows, width, values, bounds, mark_numbers<Chunk>, parse_group,
                                 parse_number_portable);
}

}  // namespace marionette::bvh_motion
