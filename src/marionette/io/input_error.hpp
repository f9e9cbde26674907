#pragma once
// The exceptions of bad input and failed output; src/marionette/io/errors.hpp says which style is used where.
#include <stdexcept>

namespace marionette {

// Bad input: a malformed or unreadable file. The message is complete, e.g.
// "walk.bvh:12:5: expected a number, found \"x\"". The command line exits with code 1 on it.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failed write or other output: a missing folder, a full disk, no permission. The message is complete,
// e.g. "out/walk.bvh: cannot write: No such file or directory". The command line exits with code 4 on it.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace marionette
