#pragma once
// The row loops of bvh_motion, included by translation units compiled for different instruction sets.
// Everything here has internal linkage (an unnamed namespace), so the linker never merges the copy built for
// one set with another's.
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

// The row-relative offsets where the numbers of a row (runs of non-blank bytes) start and end (the blank
// after, or the row's end), in pairs: bounds[2 j] and bounds[2 j + 1] for number j. One pass over the row a
// chunk of vector bytes at a time; starts and ends are the same bits (where a byte differs from the one
// before), extracted together. Returns how many numbers there are, or stops once there are more than
// `limit`. `bounds` holds 2 `limit` + 128 offsets; `readable` bytes from `row` may be read. `Chunk` is the
// instruction set's part: Mask (one bit per byte of a chunk), blank_bits(bytes) (the blank bytes of the chunk
// at `bytes`, loaded unaligned) and append_offsets(mask, base, out) (writes base + the position of each set
// bit, returns how many).
template <class Chunk>
std::size_t mark_numbers(const char* row, std::size_t length, std::size_t readable, std::size_t limit,
                         std::uint16_t* bounds) {
  using Mask = typename Chunk::Mask;
  constexpr std::size_t kWidth = sizeof(Mask) * 8;
  std::size_t count = 0;  // starts and ends
  Mask carry = 0;         // the byte before the chunk is part of a number
  // `<=`: where a row fills its last chunk, the end of its last number lies in the next.
  for (std::size_t i = 0; i <= length; i += kWidth) {
    Mask blank;
    if (i + kWidth <= readable) {
      blank = Chunk::blank_bits(row + i);
    } else {  // the end of the text: a copy, so that nothing past it is read
      alignas(64) char tail[kWidth] = {};
      for (std::size_t k = 0; i + k < readable && k < kWidth; ++k) tail[k] = row[i + k];
      blank = Chunk::blank_bits(tail);
    }
    if (length - i < kWidth) blank |= static_cast<Mask>(~Mask{0} << (length - i));  // past the row: blank
    const Mask before =
        static_cast<Mask>(static_cast<Mask>(~blank) << 1) | carry;  // the byte before each is in a number
    carry = static_cast<Mask>(~blank) >> (kWidth - 1);
    count += Chunk::append_offsets(static_cast<Mask>(~blank ^ before), i, bounds + count);
    if (count > 2 * limit + 1) break;  // an odd count has a number still open
  }
  return count / 2;
}

// The `n` numbers of a group that its vector path leaves to `parse` (the portable parser), one by one.
template <class ParseNumber>
bool parse_each(const char* row, const char* text_end, const std::uint16_t* bounds, unsigned n, double* out,
                ParseNumber parse) {
  for (unsigned j = 0; j < n; ++j) {
    const char* const p = row + bounds[2 * j];
    if (*p == '+' || parse(p, text_end, out[j]) != row + bounds[2 * j + 1]) return false;
  }
  return true;
}

// The AVX2 and AVX-512 loop: each row's numbers marked (16-bit offsets into the row of where each starts and
// ends: `bounds` holds 2 `width` + 128), then parsed kGroup at a time by `parse_group`, which declines
// (returns false) what its vector path does not read; those groups go to `parse` afterwards, up to 64 groups
// at a time, so that the vector loop makes no calls (its constants stay in registers). Rows are shorter
// than 65 472 bytes.
template <unsigned kGroup, class MarkNumbers, class ParseGroup, class ParseNumber>
bool parse_rows_in_groups(const char* text, std::size_t size, const std::uint32_t* begin, const std::uint32_t* end,
                          std::size_t rows, std::size_t width, double* values, std::uint16_t* bounds,
                          MarkNumbers mark_numbers, ParseGroup parse_group, ParseNumber parse) {
  const char* const text_end = text + size;
  const auto group_size = [&](std::size_t g) { return static_cast<unsigned>(width - g < kGroup ? width - g : kGroup); };
  for (std::size_t r = 0; r < rows; ++r) {
    const char* const row = text + begin[r];
    if (mark_numbers(row, end[r] - begin[r], size - begin[r], width, bounds) != width) return false;
    double* const v = values + r * width;
    for (std::size_t first = 0; first < width; first += 64 * kGroup) {
      const std::size_t last = width - first < 64 * kGroup ? width : first + 64 * kGroup;
      std::uint64_t declined = 0;  // a bit per group
      for (std::size_t g = first; g < last; g += kGroup)
        declined |= std::uint64_t{!parse_group(row, text_end, bounds + 2 * g, group_size(g), v + g)}
                    << (g - first) / kGroup;
      for (; declined != 0; declined &= declined - 1) {
        const std::size_t g = first + kGroup * static_cast<std::size_t>(__builtin_ctzll(declined));
        if (!parse_each(row, text_end, bounds + 2 * g, group_size(g), v + g, parse)) return false;
      }
    }
  }
  return true;
}

}  // namespace
