#pragma once
// The fast path for BVH motion rows. Rows are the non-blank lines; each holds `width` numbers. A blank mask
// marks where every number of a row starts, so the numbers parse independently of each other: with AVX-512,
// eight numbers to a vector; with AVX2, four; with SSE4.1, one to a vector, overlapped by the CPU. Without
// any, four rows are parsed interleaved with the portable parser of number.hpp. The best the SIMD target in
// force allows (marionette/platform/simd_target.hpp) is chosen at run time.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace marionette::bvh_motion {

struct Rows {
  std::vector<std::uint32_t> begin;  // offset of the row's first non-blank byte
  std::vector<std::uint32_t> end;    // offset of its line break, or the end of the block
};

// The instruction sets the row loops are written for; tests run each one this CPU supports.
enum class RowParser { Portable, Sse41, Avx2, Avx512 };
bool supported(RowParser parser);
RowParser best_row_parser();  // the fastest the SIMD target in force allows

// The first `max_rows` non-blank lines of `block` (shorter than 4 GiB). Returns the offset just after the
// last one found. (AVX-512 looks for line breaks 64 bytes at a time, the others 16.)
std::size_t find_rows(std::string_view block, std::size_t max_rows, Rows& out, RowParser parser = best_row_parser());

// Parses every row into values[row * width + column]. Returns false, with values unspecified, when some row
// is not exactly `width` plain finite numbers separated by blanks: the caller reads the rows again to say what
// is wrong and where (and to accept the rare forms this path leaves to it, such as a leading '+').
bool parse_rows(std::string_view block, const Rows& rows, std::size_t width, double* values,
                RowParser parser = best_row_parser());

}  // namespace marionette::bvh_motion
