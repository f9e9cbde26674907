#pragma once
// The bvh_test binary replaces global operator new to record the largest single request, so a test can check
// that parsing a header does not allocate by the sizes it declares.
#include <cstddef>

namespace marionette::testing {

// Starts recording from zero; returns the largest request since the last reset.
void reset_largest_allocation();
std::size_t largest_allocation();

}  // namespace marionette::testing
