#pragma once
// Tests that run programs: the `marionette` program (MARIONETTE_BIN, which CTest sets) or any other, as a
// child process with stdout and stderr captured through files, and fresh temporary folders.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/io/file.hpp"
#include "support/sanitizer.hpp"

extern char** environ;

namespace marionette::testing {

// A fresh folder under the system temp folder, removed afterwards.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "marionette-test-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::string marionette_bin() {
  const char* bin = std::getenv("MARIONETTE_BIN");
  return bin != nullptr ? bin : "";
}

// How a child runs: within `timeout_s` (an alarm, kept across exec, ends one that hangs) and, where
// `max_address_space` is not 0, with at most that many bytes of address space (allocations past it fail).
struct Limits {
  unsigned timeout_s = 300;
  rlim_t max_address_space = 0;
};

// Starts `args` with `env` added to the environment, stdout and stderr into the given files (stdout may be a
// device, such as /dev/full). Returns the pid.
inline pid_t spawn(const std::vector<std::string>& args, const std::vector<std::string>& env,
                   const std::filesystem::path& out, const std::filesystem::path& err, Limits limits = {}) {
  std::vector<std::string> environment = env;
  for (char** e = environ; *e != nullptr; ++e) environment.emplace_back(*e);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) ::_exit(126);
    std::vector<char*> argv, envp;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    for (const std::string& v : environment) envp.push_back(const_cast<char*>(v.c_str()));
    argv.push_back(nullptr);
    envp.push_back(nullptr);
    if (limits.max_address_space != 0) {
      const rlimit address_space{limits.max_address_space, limits.max_address_space};
      if (::setrlimit(RLIMIT_AS, &address_space) != 0) ::_exit(126);
    }
    ::alarm(limits.timeout_s);
    ::execvpe(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  return pid;
}

struct Result {
  int code = -1;  // the exit status, or 128 + the signal that ended it
  std::string out, err;
};

// The exit status of child `pid`, once it ends, or 128 + the signal that ended it.
inline int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Runs `args` (the program first) to its end.
inline Result run(const std::vector<std::string>& args, const std::vector<std::string>& env = {}, Limits limits = {}) {
  const TempDir dir;
  const pid_t pid = spawn(args, env, dir / "out", dir / "err", limits);
  Result r;
  if (pid < 0) {
    ADD_FAILURE() << "fork failed";
    return r;
  }
  r.code = wait_for(pid);
  EXPECT_NE(r.code, 127) << "cannot run " << args.front();
  EXPECT_NE(r.code, 128 + SIGALRM) << "timed out: " << args.front();
  r.out = read_file(dir / "out");
  r.err = read_file(dir / "err");
  return r;
}

// The command line of `marionette ARGS...`; empty (and a failure) where MARIONETTE_BIN is not set.
inline std::vector<std::string> marionette_command(const std::vector<std::string>& args) {
  const std::string bin = marionette_bin();
  if (bin.empty()) {
    ADD_FAILURE() << "MARIONETTE_BIN is not set (ctest sets it to the marionette program)";
    return {};
  }
  std::vector<std::string> argv = {bin};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

// Runs `marionette ARGS...` (within a minute unless told otherwise).
inline Result run_marionette(const std::vector<std::string>& args, Limits limits = {.timeout_s = 60}) {
  const std::vector<std::string> argv = marionette_command(args);
  if (argv.empty()) return {};
  return run(argv, {}, limits);
}

// Runs `marionette ARGS...` as the hostile-input sweep of issue 16 did: under `timeout 20` and, except under
// AddressSanitizer (whose shadow memory needs terabytes of address space), `prlimit --as=1000000000`. A hang
// exits 124, a signal 128 + its number.
inline Result run_marionette_bounded(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"timeout", "20"};
  if (!kAddressSanitizer) argv.insert(argv.end(), {"prlimit", "--as=1000000000"});
  const std::vector<std::string> command = marionette_command(args);
  if (command.empty()) return {};
  argv.insert(argv.end(), command.begin(), command.end());
  return run(argv, {}, {.timeout_s = 60});
}

}  // namespace marionette::testing
