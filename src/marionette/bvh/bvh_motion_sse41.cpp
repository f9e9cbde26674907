// The SSE4.1 number parser of bvh_motion. This unit is compiled with -msse4.1 and runs only where the CPU has
// it (bvh_motion.cpp checks); it includes no library headers with inline code, so nothing compiled for SSE4.1
// can be linked into the portable paths.
#include <cstddef>
#include <cstdint>

#include <immintrin.h>

#include "marionette/bvh/bvh_motion_loop.hpp"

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

constexpr double kPowersOfTen[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                   1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

// A plain decimal of at most 15 digits that ends inside one 16-byte window: the digits are gathered (the dot
// shuffled out) into 16 right-aligned lanes and summed by multiply-adds, then m / 10^k is one correctly rounded
// division, as from_chars would round. Anything else goes to the portable parser. Returns the end of the
// number, or p itself where there is none (a leading '+' included): the caller checks how much was read.
// kChecked: p may lie within 32 bytes of the end of the text.
template <bool kChecked>
[[gnu::always_inline]] inline const char* parse_number_sse41(const char* p, const char* end, double& out) {
  const char* const start = p;
  if (!kChecked || end - p >= 32) {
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
      const __m128i source = _mm_load_si128(reinterpret_cast<const __m128i*>(kGather.masks[int_digits][count]));
      const __m128i aligned = _mm_shuffle_epi8(digits, source);
      const __m128i pairs =
          _mm_maddubs_epi16(aligned, _mm_setr_epi8(10, 1, 10, 1, 10, 1, 10, 1, 10, 1, 10, 1, 10, 1, 10, 1));
      const __m128i quads = _mm_madd_epi16(pairs, _mm_setr_epi16(100, 1, 100, 1, 100, 1, 100, 1));
      const __m128i packed = _mm_packus_epi32(quads, quads);
      const __m128i octets = _mm_madd_epi16(packed, _mm_setr_epi16(10000, 1, 10000, 1, 10000, 1, 10000, 1));
      const auto high = static_cast<std::uint32_t>(_mm_cvtsi128_si32(octets));
      const auto low = static_cast<std::uint32_t>(_mm_extract_epi32(octets, 1));
      const __m128d v =
          _mm_set_sd(static_cast<double>(std::uint64_t{high} * 100000000u + low) / kPowersOfTen[frac_digits]);
      const __m128i sign = _mm_cvtsi64_si128(static_cast<long long>(std::uint64_t{negative} << 63));
      out = _mm_cvtsd_f64(_mm_xor_pd(v, _mm_castsi128_pd(sign)));
      return p + length;
    }
  }
  const char* const q = *start == '+' ? nullptr : parse_number_portable(start, end, out);
  return q == nullptr ? start : q;
}

// The blank bytes (space, tab, vertical tab, form feed: a row holds no line breaks) of the 16 at p, as bits.
inline unsigned blank_bits(const char* p) {
  const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  const __m128i space = _mm_cmpeq_epi8(v, _mm_set1_epi8(' '));
  const __m128i from_tab = _mm_sub_epi8(v, _mm_set1_epi8('\t'));  // '\t' 9 to '\f' 12
  const __m128i control = _mm_cmpeq_epi8(_mm_min_epu8(from_tab, _mm_set1_epi8(3)), from_tab);
  return static_cast<unsigned>(_mm_movemask_epi8(_mm_or_si128(space, control)));
}

struct RowNumbers {
  std::size_t count = 0;      // numbers: runs of non-blank bytes
  std::size_t non_blank = 0;  // bytes in them
};

// Marks where the numbers of row [begin, end) start (a non-blank byte after a blank one), one bit per byte in
// `starts`, 64 bytes a word.
inline RowNumbers mark_numbers(const char* text, std::size_t size, std::size_t begin, std::size_t end,
                               std::uint64_t* starts) {
  RowNumbers row;
  std::uint64_t before = 1;  // the byte before the row counts as blank
  for (std::size_t i = begin; i < end; i += 64) {
    std::uint64_t blanks = 0;
    if (i + 64 <= size) {
      for (int k = 0; k < 4; ++k) blanks |= std::uint64_t{blank_bits(text + i + 16 * k)} << (16 * k);
    } else {
      for (std::size_t k = 0; k < 64 && i + k < size; ++k) blanks |= std::uint64_t{is_blank(text[i + k])} << k;
    }
    if (end - i < 64) blanks |= ~0ull << (end - i);  // past the row: blank
    const std::uint64_t first = ~blanks & (blanks << 1 | before);
    before = blanks >> 63;
    row.count += static_cast<std::size_t>(__builtin_popcountll(first));
    row.non_blank += static_cast<std::size_t>(__builtin_popcountll(~blanks));
    *starts++ = first;
  }
  return row;
}

// Parses the `width` numbers that `starts` marks in the row at `begin`. A number never reads past a blank, so
// the row is well formed exactly when the numbers read cover every non-blank byte: one sum per row instead of
// a check per number.
template <bool kChecked>
inline bool parse_numbers(const char* text, std::size_t size, std::size_t begin, const std::uint64_t* starts,
                          const RowNumbers& row, double* values) {
  const char* const text_end = text + size;
  const char* base = text + begin;
  std::uint64_t word = *starts;
  std::size_t read = 0;
  for (std::size_t c = 0; c < row.count; ++c) {
    while (word == 0) {  // the next word: every eighth number or so
      word = *++starts;
      base += 64;
    }
    const char* const p = base + __builtin_ctzll(word);
    word &= word - 1;
    read += static_cast<std::size_t>(parse_number_sse41<kChecked>(p, text_end, values[c]) - p);
  }
  return read == row.non_blank;
}

}  // namespace

// Where each number starts comes from a blank mask, not from where the previous one ended, so the numbers of
// a row parse independently and the CPU overlaps them. `starts` holds a bit per byte of the longest row.
bool parse_rows_sse41(const char* text, std::size_t size, const std::uint32_t* begin, const std::uint32_t* end,
                      std::size_t rows, std::size_t width, double* values, std::uint64_t* starts) {
  for (std::size_t r = 0; r < rows; ++r) {
    const RowNumbers row = mark_numbers(text, size, begin[r], end[r], starts);
    if (row.count != width) return false;
    double* const v = values + r * width;
    // Numbers read 16 bytes beyond their start; only the last rows need the bound checked.
    const bool ok = end[r] + 32 <= size ? parse_numbers<false>(text, size, begin[r], starts, row, v)
                                        : parse_numbers<true>(text, size, begin[r], starts, row, v);
    if (!ok) return false;
  }
  return true;
}

}  // namespace marionette::bvh_motion
