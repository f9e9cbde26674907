#include "marionette/bvh/bvh_motion.hpp"

#include <algorithm>
#include <bit>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "marionette/bvh/bvh_motion_loop.hpp"
#include "marionette/io/number.hpp"
#include "marionette/platform/simd_target.hpp"

namespace marionette::bvh_motion {

// In bvh_motion_sse41.cpp, bvh_motion_avx2.cpp and bvh_motion_avx512.cpp, each compiled for its instruction
// set.
bool parse_rows_sse41(const char* text, std::size_t size, const std::uint32_t* begin, const std::uint32_t* end,
                      std::size_t rows, std::size_t width, double* values, std::uint64_t* starts);
bool parse_rows_avx2(const char* text, std::size_t size, const std::uint32_t* begin, const std::uint32_t* end,
                     std::size_t rows, std::size_t width, double* values, std::uint16_t* bounds);
bool parse_rows_avx512(const char* text, std::size_t size, const std::uint32_t* begin, const std::uint32_t* end,
                       std::size_t rows, std::size_t width, double* values, std::uint16_t* bounds);
std::size_t find_line_break_avx512(const char* text, std::size_t from, std::size_t size);
std::size_t find_line_break_avx2(const char* text, std::size_t from, std::size_t size);

// A number that must be finite (BVH motion has no use for inf or nan). Also the SIMD units' way to the rare
// cases (exponents, long mantissas, the end of the buffer), so that they include no inline library code.
const char* parse_number_portable(const char* p, const char* end, double& out) {
  const char* q = parse_number(p, end, out);
  return q != nullptr && out - out == 0.0 ? q : nullptr;
}

namespace {

inline bool is_line_break(char c) { return c == '\n' || c == '\r'; }
inline bool is_space(char c) { return is_line_break(c) || is_blank(c); }

std::size_t find_line_break(const char* text, std::size_t from, std::size_t size) {
  std::size_t i = from;
#if defined(__SSE2__)
  const __m128i lf = _mm_set1_epi8('\n'), cr = _mm_set1_epi8('\r');
  for (; i + 16 <= size; i += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(text + i));
    const auto bits =
        static_cast<unsigned>(_mm_movemask_epi8(_mm_or_si128(_mm_cmpeq_epi8(v, lf), _mm_cmpeq_epi8(v, cr))));
    if (bits != 0) return i + static_cast<std::size_t>(std::countr_zero(bits));
  }
#endif
  while (i < size && !is_line_break(text[i])) ++i;
  return i;
}

}  // namespace

bool supported(RowParser parser) {
#if defined(__x86_64__) || defined(__i386__)
  static const bool vbmi = __builtin_cpu_supports("avx512vbmi") && __builtin_cpu_supports("avx512vbmi2");
  switch (parser) {
    case RowParser::Portable: return true;
    case RowParser::Sse41: return cpu_supports(SimdTarget::Sse4);
    case RowParser::Avx2: return cpu_supports(SimdTarget::Avx2);
    case RowParser::Avx512: return cpu_supports(SimdTarget::Avx512) && vbmi;
  }
  return false;
#else
  return parser == RowParser::Portable;
#endif
}

RowParser best_row_parser() {
  switch (simd_target()) {
    case SimdTarget::Avx512:
      if (supported(RowParser::Avx512)) return RowParser::Avx512;
      [[fallthrough]];
    case SimdTarget::Avx2: return RowParser::Avx2;
    case SimdTarget::Sse4: return RowParser::Sse41;
    case SimdTarget::Scalar: break;
  }
  return RowParser::Portable;
}

std::size_t find_rows(std::string_view block, std::size_t max_rows, Rows& out, RowParser parser) {
  const auto line_break = !supported(parser)            ? find_line_break
                          : parser == RowParser::Avx512 ? find_line_break_avx512
                          : parser == RowParser::Avx2   ? find_line_break_avx2
                                                        : find_line_break;
  out.begin.clear();
  out.end.clear();
  const char* const text = block.data();
  const std::size_t size = block.size();
  std::size_t pos = 0;
  while (out.begin.size() < max_rows) {
    while (pos < size && is_space(text[pos])) ++pos;
    if (pos == size) break;
    const std::size_t stop = line_break(text, pos, size);
    out.begin.push_back(static_cast<std::uint32_t>(pos));
    out.end.push_back(static_cast<std::uint32_t>(stop));
    pos = stop;
  }
  return pos;
}

bool parse_rows(std::string_view block, const Rows& rows, std::size_t width, double* values, RowParser parser) {
  if (!supported(parser)) return false;
  std::size_t longest = 0;
  if (parser != RowParser::Portable)
    for (std::size_t r = 0; r < rows.begin.size(); ++r)
      longest = std::max<std::size_t>(longest, rows.end[r] - rows.begin[r]);
  // The AVX-512 and AVX2 paths keep 16-bit offsets into a row.
  if ((parser == RowParser::Avx512 || parser == RowParser::Avx2) && longest < 65472) {
    std::vector<std::uint16_t> bounds(2 * width + 128);
    return (parser == RowParser::Avx512 ? parse_rows_avx512 : parse_rows_avx2)(
        block.data(), block.size(), rows.begin.data(), rows.end.data(), rows.begin.size(), width, values,
        bounds.data());
  }
  if (parser != RowParser::Portable) {
    std::vector<std::uint64_t> starts(longest / 64 + 1);  // a bit per byte of a row
    return parse_rows_sse41(block.data(), block.size(), rows.begin.data(), rows.end.data(), rows.begin.size(), width,
                            values, starts.data());
  }
  return parse_rows_with(block.data(), block.size(), rows.begin.data(), rows.end.data(), rows.begin.size(), width,
                         values, parse_number_portable);
}

}  // namespace marionette::bvh_motion
