#pragma once
namespace marionette::testing {
// Heap allocations (malloc, calloc, realloc) so far in this process; -1 where they cannot be counted
// (AddressSanitizer builds).
long allocation_count();
}  // namespace marionette::testing
