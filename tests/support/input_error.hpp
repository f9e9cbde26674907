#pragma once
// How tests read an error message: the InputError a call throws, as text.
#include <string>
#include <string_view>

#include "marionette/io/input_error.hpp"

namespace marionette::testing {

// What input_error_of gives for a call that returns without throwing.
inline constexpr std::string_view kNoError = "(no error)";

// The message of the InputError that `call` throws, or kNoError when it throws none (other exceptions pass).
template <class Call>
std::string input_error_of(Call&& call) {
  try {
    call();
  } catch (const InputError& e) {
    return e.what();
  }
  return std::string(kNoError);
}

}  // namespace marionette::testing
