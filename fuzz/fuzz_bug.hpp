// How a harness reports a bug: what was broken on stderr, then abort(), which libFuzzer records as a crash and
// saves the input that caused it.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

[[noreturn]] inline void fuzz_bug(const char* what, const std::string& detail = {}) {
  std::fprintf(stderr, "bug: %s %s\n", what, detail.c_str());
  std::abort();
}
