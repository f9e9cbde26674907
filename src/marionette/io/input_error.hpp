#pragma once
#include <stdexcept>

namespace marionette {

// Bad input: a malformed or unreadable file. The message is complete, e.g.
// "walk.bvh:12:5: expected a number, found \"x\"". The command line exits with code 1 on it.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace marionette
