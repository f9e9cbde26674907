#pragma once
// The row loop of bvh_motion, included by two translation units compiled for different instruction sets.
// Everything here has internal linkage (an unnamed namespace), so the linker never merges the SSE4.1 copy
// with the portable one.
#include <cstddef>
#include <cstdint>

namespace {

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; }

// One number of a row at p (which is below row_end). Returns the position after it, or nullptr.
template <class ParseNumber>
inline const char* next_value(const char* p, const char* row_end, const char* text_end, double& out,
                              ParseNumber parse) {
  while (p < row_end && is_blank(*p)) ++p;
  if (p == row_end || *p == '+') return nullptr;
  const char* q = parse(p, text_end, out);  // finite numbers only
  if (q == nullptr || (q != row_end && !is_blank(*q))) return nullptr;
  return q;
}

inline bool row_done(const char* p, const char* row_end) {
  while (p < row_end && is_blank(*p)) ++p;
  return p == row_end;
}

template <class ParseNumber>
bool parse_rows_with(const char* text, std::size_t size, const std::uint32_t* begin, const std::uint32_t* end,
                     std::size_t rows, std::size_t width, double* values, ParseNumber parse) {
  const char* const text_end = text + size;
  constexpr std::size_t kLanes = 4;  // rows in flight
  std::size_t r = 0;
  for (; r + kLanes <= rows; r += kLanes) {
    const char* p[kLanes];
    const char* stop[kLanes];
    double* v[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l) {
      p[l] = text + begin[r + l];
      stop[l] = text + end[r + l];
      v[l] = values + (r + l) * width;
    }
    for (std::size_t c = 0; c < width; ++c) {
      bool ok = true;
      for (std::size_t l = 0; l < kLanes; ++l) {
        p[l] = next_value(p[l], stop[l], text_end, v[l][c], parse);
        ok = ok && p[l] != nullptr;
      }
      if (!ok) return false;
    }
    for (std::size_t l = 0; l < kLanes; ++l)
      if (!row_done(p[l], stop[l])) return false;
  }
  for (; r < rows; ++r) {
    const char* a = text + begin[r];
    const char* a_end = text + end[r];
    for (std::size_t c = 0; c < width; ++c)
      if ((a = next_value(a, a_end, text_end, values[r * width + c], parse)) == nullptr) return false;
    if (!row_done(a, a_end)) return false;
  }
  return true;
}

}  // namespace
