#pragma once
// One error policy for the library and the `marionette` command line.
//
// - Input that a user can hand us (files, their names, command-line values that reach the library) is
//   checked, and a problem with it throws InputError with a complete message: "FILE:LINE:COL: expected X,
//   found Y", or "FILE: JSON.PATH: expected X, found Y" for glTF and other JSON. Readers, project and
//   joint-limit loading throw it; so does any library function that such input reaches.
// - A failed write or other output throws OutputError ("FILE: cannot write: REASON"); writes are atomic
//   (write_file_atomically), so a failure leaves the old file or none.
// - Bad command-line usage throws cli::UsageError (src/cli/commands.hpp), or CLI11's own errors.
// - Validators of a whole structure (validate_pose_keys, validate_track_clip) return the first problem
//   as text, "" when there is none, so that each caller words the failure: readers throw it as InputError
//   with the file's name, writers (format_project) as the internal error below.
// - Jobs (LocalToModelJob, SkinningJob, IkSolveJob, ...) take caller-owned buffers and return bool from
//   validate() and run(), the ozz-animation shape: they run per frame, where the caller checked its inputs
//   once and an exception would only cost. IK results carry `valid` for the same reason.
// - A precondition that only a bug in our own code can break (buffer sizes that do not match the skeleton,
//   a mesh not as validate_skinned_mesh leaves it) throws std::invalid_argument or std::logic_error: it is
//   an internal error, never the user's.
#include "marionette/io/input_error.hpp"

namespace marionette {

// The exit codes of `marionette`, as README documents them.
namespace exit_code {
inline constexpr int kDone = 0;
inline constexpr int kBadInput = 1;       // InputError: a malformed or unreadable input file
inline constexpr int kBadUsage = 2;       // cli::UsageError or a CLI11 error: wrong options or values
inline constexpr int kInternalError = 3;  // anything else: out of memory, or a bug to be reported
inline constexpr int kOutputFailed = 4;   // OutputError: a failed write
}  // namespace exit_code

}  // namespace marionette
