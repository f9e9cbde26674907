#pragma once
// A structural index of a text block, built 16 bytes at a time with SSE2 (part of every x86-64 CPU): where
// each whitespace-separated token starts and where each line break ('\n' or '\r') is. Parsing from the index
// makes each number independent of the one before it, so the CPU overlaps them instead of waiting on the
// scan.
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace marionette {

class TokenIndex {
 public:
  // Indexes `text`, reusing the storage of the last call. Whitespace is ' ', '\t', '\n', '\r', '\f' and
  // '\v'. The text must be shorter than 4 GiB.
  void build(std::string_view text);

  std::span<const std::uint32_t> token_starts() const { return {starts_.get(), start_count_}; }
  std::span<const std::uint32_t> line_breaks() const { return line_breaks_; }  // CRLF gives two

 private:
  // Uninitialised storage: the scan writes 8 slots per block whatever it finds, and counts the real ones.
  std::unique_ptr<std::uint32_t[]> starts_;
  std::size_t start_capacity_ = 0;
  std::size_t start_count_ = 0;
  std::vector<std::uint32_t> line_breaks_;
};

}  // namespace marionette
