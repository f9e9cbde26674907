#include "marionette/io/token_index.hpp"

#include <bit>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace marionette {
namespace {

// Bits set in a 16-bit mask. std::popcount is a library call on baseline x86-64 (no POPCNT instruction).
inline int popcount16(std::uint32_t x) {
  x = x - ((x >> 1) & 0x5555u);
  x = (x & 0x3333u) + ((x >> 2) & 0x3333u);
  x = (x + (x >> 4)) & 0x0f0fu;
  return static_cast<int>((x + (x >> 8)) & 0x1fu);
}

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

}  // namespace

void TokenIndex::build(std::string_view text) {
  const char* const data = text.data();
  const std::size_t n = text.size();
  // A token takes at least one byte and a separator; 16 slots of slack for the unconditional writes.
  if (start_capacity_ < n / 2 + 1 + 16) {
    start_capacity_ = n / 2 + 1 + 16;
    starts_.reset(new std::uint32_t[start_capacity_]);
  }
  line_breaks_.clear();
  std::uint32_t* out = starts_.get();
  std::size_t count = 0;
  std::size_t i = 0;
  bool previous_is_space = true;
#if defined(__SSE2__)
  const __m128i space = _mm_set1_epi8(' '), tab = _mm_set1_epi8('\t'), lf = _mm_set1_epi8('\n'),
                cr = _mm_set1_epi8('\r'), ff = _mm_set1_epi8('\f'), vt = _mm_set1_epi8('\v');
  for (; i + 16 <= n; i += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(data + i));
    const __m128i breaks = _mm_or_si128(_mm_cmpeq_epi8(v, lf), _mm_cmpeq_epi8(v, cr));
    const __m128i blanks = _mm_or_si128(_mm_or_si128(_mm_cmpeq_epi8(v, space), _mm_cmpeq_epi8(v, tab)),
                                        _mm_or_si128(_mm_cmpeq_epi8(v, ff), _mm_cmpeq_epi8(v, vt)));
    const auto ws = static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_or_si128(breaks, blanks)));
    std::uint32_t nl = static_cast<std::uint32_t>(_mm_movemask_epi8(breaks));
    std::uint32_t starts = ~ws & ((ws << 1) | (previous_is_space ? 1u : 0u)) & 0xffffu;
    previous_is_space = (ws >> 15) & 1u;
    // At most 8 tokens start in 16 bytes: write 8 slots (branch-free), keep popcount of them.
    const int found = popcount16(starts);
    const auto base = static_cast<std::uint32_t>(i);
    for (int k = 0; k < 8; ++k) {
      out[count + k] = base + static_cast<std::uint32_t>(std::countr_zero(starts | 0x10000u));
      starts &= starts - 1;
    }
    count += found;
    while (nl != 0) {
      line_breaks_.push_back(base + static_cast<std::uint32_t>(std::countr_zero(nl)));
      nl &= nl - 1;
    }
  }
#endif
  for (; i < n; ++i) {
    const char c = data[i];
    const bool blank = is_space(c);
    if (!blank && previous_is_space) out[count++] = static_cast<std::uint32_t>(i);
    if (c == '\n' || c == '\r') line_breaks_.push_back(static_cast<std::uint32_t>(i));
    previous_is_space = blank;
  }
  start_count_ = count;
}

}  // namespace marionette
