#pragma once
// Whether the tests (and so the programs they run, built alike) have AddressSanitizer, which reserves
// terabytes of address space: address-space limits do not apply to them.

namespace marionette::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

}  // namespace marionette::testing
