#pragma once
#include <stdexcept>

namespace marionette {

// A write that failed: a missing or read-only folder, a full disk, a file past RLIMIT_FSIZE, a path that is
// no regular file to replace. The message is complete ("out.bvh: cannot write: File too large"). The command
// line exits with code 4 on it, apart from bad input (InputError, code 1).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace marionette
