#include "marionette/io/child_process.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#if defined(__SANITIZE_ADDRESS__)
#define MARIONETTE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MARIONETTE_ASAN 1
#endif
#endif

namespace marionette {
namespace {

constexpr int kOutOfMemoryStatus = 71;
constexpr int kExceptionStatus = 70;

// The address space this process has mapped now (/proc/self/statm), so that the child's limit adds to it:
// an app with OpenGL drivers loaded has gigabytes mapped before the work allocates anything.
std::size_t mapped_bytes() {
  std::FILE* statm = std::fopen("/proc/self/statm", "r");
  if (statm == nullptr) return 0;
  unsigned long pages = 0;
  const bool read = std::fscanf(statm, "%lu", &pages) == 1;
  std::fclose(statm);
  return read ? pages * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE)) : 0;
}

bool write_all(int fd, const std::string& bytes) {
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

[[noreturn]] void run_child(int fd, const std::function<void(std::string&)>& work, std::size_t address_space) {
  // A crash is expected here now and then: no core file for it.
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
#ifndef MARIONETTE_ASAN
  rlimit as{};
  if (address_space > 0 && ::getrlimit(RLIMIT_AS, &as) == 0 &&
      (as.rlim_cur == RLIM_INFINITY || as.rlim_cur > address_space)) {
    as.rlim_cur = address_space;
    ::setrlimit(RLIMIT_AS, &as);
  }
#else
  (void)address_space;
#endif
  // The parent reads the reply; a parent that stopped reading makes write fail rather than kill with SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  int status = 0;
  try {
    std::string reply;
    work(reply);
    status = write_all(fd, reply) ? 0 : kExceptionStatus;
  } catch (const std::bad_alloc&) {
    status = kOutOfMemoryStatus;
  } catch (...) {
    status = kExceptionStatus;
  }
  ::_exit(status);
}

}  // namespace

std::string ChildOutcome::describe(const ChildLimits& limits) const {
  switch (end) {
    case End::Replied: return "one that it imported";
    case End::OutOfMemory: return fmt::format("one that needs more than {} MiB of memory", limits.memory_bytes >> 20);
    case End::Signaled: {
      const char* name = ::sigabbrev_np(signal);
      return fmt::format("one that crashed it (signal {}, SIG{})", signal, name != nullptr ? name : "?");
    }
    case End::Exited: return fmt::format("one that crashed it (exit status {})", exit_status);
    case End::TimedOut: return fmt::format("one that it did not finish within {} s", limits.seconds);
    case End::ReplyTooLarge:
      return fmt::format("one that makes more than {} MiB of data", limits.max_reply_bytes >> 20);
  }
  return "";
}

ChildOutcome run_in_child(const std::function<void(std::string& reply)>& work, const ChildLimits& limits) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
  const std::size_t address_space = limits.memory_bytes + mapped_bytes();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(fmt::format("fork: {}", std::strerror(error)));
  }
  if (pid == 0) {
    ::close(fds[0]);
    run_child(fds[1], work, address_space);
  }
  ::close(fds[1]);

  ChildOutcome outcome;
  using Clock = std::chrono::steady_clock;
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limits.seconds));
  bool stopped = false;  // killed here, for the time limit or the size of the reply
  char buffer[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    pollfd p{fds[0], POLLIN, 0};
    const int ready = left > 0 ? ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1 << 30))) : 0;
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      outcome.end = ChildOutcome::End::TimedOut;
      stopped = true;
      break;
    }
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the end of the reply: the child closed the pipe by exiting
    if (outcome.reply.size() + static_cast<std::size_t>(n) > limits.max_reply_bytes) {
      outcome.end = ChildOutcome::End::ReplyTooLarge;
      stopped = true;
      break;
    }
    outcome.reply.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (stopped) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (stopped) {
    outcome.reply.clear();
    return outcome;
  }
  if (WIFSIGNALED(status)) {
    outcome.end = ChildOutcome::End::Signaled;
    outcome.signal = WTERMSIG(status);
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == kOutOfMemoryStatus) {
    outcome.end = ChildOutcome::End::OutOfMemory;
  } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    outcome.end = ChildOutcome::End::Exited;
    outcome.exit_status = WEXITSTATUS(status);
  }
  if (outcome.end != ChildOutcome::End::Replied) outcome.reply.clear();
  return outcome;
}

}  // namespace marionette
