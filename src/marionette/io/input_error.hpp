#pragma once
// The exceptions of bad input and failed output; src/marionette/io/errors.hpp says which style is used where.
#include <stdexcept>
#include <string>

namespace marionette {

// Bad input: a malformed or unreadable file. The message is complete, e.g.
// "walk.bvh:12:5: expected a number, found \"x\"". The command line exits with code 1 on it.
// A NUL that a file put into the message (a name, a path) is written as \0, since what() ends at the first.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(escape_nul(message)) {}
  explicit InputError(const char* message) : std::runtime_error(message) {}

 private:
  static std::string escape_nul(const std::string& message) {
    std::string out;
    out.reserve(message.size());
    for (char c : message) c == '\0' ? out += "\\0" : out += c;
    return out;
  }
};

// A failed write or other output: a missing folder, a full disk, no permission. The message is complete,
// e.g. "out/walk.bvh: cannot write: No such file or directory". The command line exits with code 4 on it.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace marionette
