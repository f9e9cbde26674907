#pragma once
// Work that may crash, hang or exhaust memory on hostile input (assimp's importers, which are not hardened),
// run in a forked child process under limits, so that none of that reaches the caller: the child writes its
// result as bytes through a pipe, and the parent learns whether it came back whole, or how the child ended.
//
// Fork safety: the child is a copy of the caller with only the calling thread, so locks that other threads
// (TBB workers, OpenGL drivers, the app's UI) held at the fork stay held in it. The work must keep to itself:
// memory (glibc's malloc is reset for the child), the file it reads and plain computation; no TBB, no OpenGL,
// no stdio to the caller's streams. The child ends with _exit, so no atexit handler or static destructor of
// the caller runs twice. A child that still blocks on some inherited lock is ended by the time limit.
#include <cstddef>
#include <functional>
#include <string>

namespace marionette {

struct ChildLimits {
  // Address space the child may map beyond what it inherits (RLIMIT_AS; not applied under AddressSanitizer,
  // whose shadow memory needs terabytes of address space).
  std::size_t memory_bytes = std::size_t{2} << 30;
  double seconds = 10.0;  // wall clock; the parent kills the child after it
  std::size_t max_reply_bytes = std::size_t{1} << 30;
};

struct ChildOutcome {
  enum class End { Replied, OutOfMemory, Signaled, Exited, TimedOut, ReplyTooLarge };
  End end = End::Replied;
  int signal = 0;       // Signaled: the signal that ended the child
  int exit_status = 0;  // Exited: its non-zero exit status
  std::string reply;    // Replied: everything `work` wrote

  // How it ended, for "found one that ...": "crashed it (signal 11, SIGSEGV)", "did not finish within 10 s".
  std::string describe(const ChildLimits& limits) const;
};

// Runs `work` in a child under `limits`; `work` appends its result to the string it is given. A std::bad_alloc
// out of `work` is OutOfMemory; any other exception out of it counts as a crash (Exited with status 70).
// Throws std::runtime_error when no child can be started (fork or pipe failed).
ChildOutcome run_in_child(const std::function<void(std::string& reply)>& work, const ChildLimits& limits);

}  // namespace marionette
