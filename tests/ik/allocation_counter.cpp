// ik_test interposes malloc, calloc and realloc to count heap allocations (Eigen allocates through malloc,
// not operator new), so a test can check that the solver's iterations allocate nothing. Not under
// AddressSanitizer, which owns malloc itself.
#include "allocation_counter.hpp"

#include <atomic>
#include <cstddef>

#if !defined(__SANITIZE_ADDRESS__)
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
}
#endif

namespace {
std::atomic<long> g_allocations{0};
}

#if !defined(__SANITIZE_ADDRESS__)
extern "C" {
void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
}
#endif

namespace marionette::testing {
long allocation_count() {
#if defined(__SANITIZE_ADDRESS__)
  return -1;
#else
  return g_allocations.load(std::memory_order_relaxed);
#endif
}
}  // namespace marionette::testing
