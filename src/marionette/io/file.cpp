#include "marionette/io/file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "marionette/io/input_error.hpp"

namespace marionette {
namespace {

std::string describe_file_type(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "something that is no file";
}

// Closes a descriptor on every path out of a scope.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(FileDescriptor&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }
  // Closes now, reporting the error close gives (a delayed write error on some file systems).
  bool close() {
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd) == 0;
  }

 private:
  int fd_;
};

// ".NAME.XXXXXX" in `folder`, NAME cut so that the whole stays within NAME_MAX bytes.
std::string temporary_pattern(const std::filesystem::path& folder, const std::string& name) {
  constexpr std::size_t kAdded = 8;  // "." before NAME, ".XXXXXX" after
  const std::string stem = name.substr(0, std::min<std::size_t>(name.size(), NAME_MAX - kAdded));
  return fmt::format("{}/.{}.XXXXXX", folder.string(), stem);
}

}  // namespace

std::string describe_non_regular_file(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "";
  return describe_file_type(st.st_mode);
}

namespace {

// A regular file opened for reading, or InputError. Its type is checked before opening, since opening a
// FIFO blocks until a writer comes (and a device may stream without end), and again on the open descriptor
// (the path may have changed in between); O_NONBLOCK keeps that second open from blocking.
FileDescriptor open_regular_file(const std::filesystem::path& path, struct stat& st) {
  const auto refuse_type = [&](mode_t mode) {
    if (const std::string type = describe_file_type(mode); !type.empty())
      throw InputError(fmt::format("{}: expected a file, found {}", path.string(), type));
  };
  if (::stat(path.c_str(), &st) == 0) refuse_type(st.st_mode);
  FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC));
  if (fd.get() < 0) throw InputError(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  if (::fstat(fd.get(), &st) != 0)
    throw InputError(fmt::format("{}: cannot read: {}", path.string(), std::strerror(errno)));
  refuse_type(st.st_mode);
  return fd;
}

}  // namespace

void require_readable_file(const std::filesystem::path& path) {
  struct stat st {};
  open_regular_file(path, st);
}

void refuse_non_regular_file(const std::filesystem::path& path) {
  if (const std::string type = describe_non_regular_file(path); !type.empty())
    throw InputError(fmt::format("{}: expected a file, found {}", path.string(), type));
}

std::string read_file(const std::filesystem::path& path, std::size_t max_bytes) {
  const std::string file = path.string();
  struct stat st {};
  const FileDescriptor fd = open_regular_file(path, st);
  const auto too_large = [&] {
    return InputError(fmt::format("{}: expected a file of at most {} bytes, found a larger one", file, max_bytes));
  };
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size > max_bytes) throw too_large();
  // One byte more than the size, to notice a file that grew since fstat.
  std::string data(size + 1, '\0');
  std::size_t filled = 0;
  for (;;) {
    if (filled == data.size()) {
      if (data.size() > max_bytes) throw too_large();
      data.resize(std::min(max_bytes + 1, data.size() * 2));
    }
    const ssize_t n = ::read(fd.get(), data.data() + filled, data.size() - filled);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(fmt::format("{}: cannot read: {}", file, std::strerror(errno)));
    if (n == 0) break;
    filled += static_cast<std::size_t>(n);
  }
  if (filled > max_bytes) throw too_large();
  data.resize(filled);
  return data;
}

std::vector<unsigned char> read_regular_file(const std::filesystem::path& path, std::size_t size) {
  struct stat st {};
  const FileDescriptor fd = open_regular_file(path, st);
  if (static_cast<std::uint64_t>(st.st_size) != size)
    throw InputError(fmt::format("{}: expected a file of {} bytes, found one of another size", path.string(), size));
  std::vector<unsigned char> data(size);
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::read(fd.get(), data.data() + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw InputError(fmt::format("{}: cannot read", path.string()));
    done += static_cast<std::size_t>(n);
  }
  return data;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const std::string file = path.string();
  const auto fail = [&](int error) {
    return OutputError(fmt::format("{}: cannot write: {}", file, std::strerror(error)));
  };
  // rename() would put a regular file in the place of a device or a FIFO; a folder fails there with a less
  // telling message.
  if (const std::string type = describe_non_regular_file(path); !type.empty())
    throw OutputError(fmt::format("{}: cannot write: expected a regular file to replace, found {}", file, type));
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::string temp = temporary_pattern(dir, path.filename().string());
  FileDescriptor fd(::mkstemp(temp.data()));
  if (fd.get() < 0) throw fail(errno);
  int error = 0;
  for (const char* p = content.data(); error == 0 && p != content.data() + content.size();) {
    const ssize_t n = ::write(fd.get(), p, static_cast<std::size_t>(content.data() + content.size() - p));
    if (n > 0)
      p += n;
    else if (n < 0 && errno != EINTR)
      error = errno;
    else if (n == 0)
      error = EIO;
  }
  if (error == 0 && ::fsync(fd.get()) != 0) error = errno;
  if (!fd.close() && error == 0) error = errno;
  // mkstemp creates 0600; give the file the usual permissions for a document.
  if (error == 0 && ::chmod(temp.c_str(), 0644) != 0) error = errno;
  if (error == 0 && std::rename(temp.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(temp.c_str());
    throw fail(error);
  }
}

std::vector<std::filesystem::path> list_folder(const std::filesystem::path& folder,
                                               const std::function<bool(const std::filesystem::path&)>& wanted,
                                               std::size_t max_files, std::string_view counted, std::string_view what) {
  std::vector<std::filesystem::path> files;
  std::error_code error;
  for (std::filesystem::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    std::error_code entry_error;  // an entry that vanished or cannot be read is no file to keep
    if (!it->is_regular_file(entry_error) || !wanted(it->path())) continue;
    files.push_back(it->path());
    if (files.size() > max_files)
      throw InputError(fmt::format("{}: expected at most {} {}, found more", folder.string(), max_files, counted));
  }
  if (error) throw InputError(fmt::format("{}: cannot list the folder: {}", folder.string(), error.message()));
  if (files.empty()) throw InputError(fmt::format("{}: expected {}, found none", folder.string(), what));
  std::sort(files.begin(), files.end());
  return files;
}

std::string lowercase_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::filesystem::path user_config_folder() {
  if (const char* config = std::getenv("XDG_CONFIG_HOME"); config != nullptr && *config != '\0')
    return std::filesystem::path(config) / "marionette";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return std::filesystem::path(home) / ".config" / "marionette";
  return {};
}

std::filesystem::path character_settings_path(std::string_view character_source, std::string_view suffix) {
  if (character_source.empty() || character_source == "builtin:") {
    const std::filesystem::path folder = user_config_folder();
    const std::string name = fmt::format("builtin{}", suffix);
    return folder.empty() ? std::filesystem::path(name) : folder / name;
  }
  return std::filesystem::path(fmt::format("{}{}", character_source, suffix));
}

}  // namespace marionette
