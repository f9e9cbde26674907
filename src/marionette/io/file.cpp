#include "marionette/io/file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "marionette/io/input_error.hpp"

namespace marionette {

std::string read_file(const std::filesystem::path& path, std::size_t max_bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw InputError(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  std::string data;
  char buffer[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buffer, 1, sizeof buffer, f);
    if (n == 0) break;
    if (data.size() + n > max_bytes) {
      std::fclose(f);
      throw InputError(fmt::format("{}: expected a file of at most {} bytes, found a larger one", path.string(),
                                   max_bytes));
    }
    data.append(buffer, n);
  }
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw InputError(fmt::format("{}: cannot read", path.string()));
  return data;
}

std::vector<unsigned char> read_regular_file(const std::filesystem::path& path, std::size_t size) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the descriptor is checked before it is read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  const auto fail = [&](std::string_view what) {
    ::close(fd);
    throw InputError(fmt::format("{}: {}", path.string(), what));
  };
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail("cannot read");
  if (!S_ISREG(st.st_mode)) fail("expected a regular file, found another kind of file");
  if (static_cast<std::uint64_t>(st.st_size) != size)
    fail(fmt::format("expected a file of {} bytes, found one of another size", size));
  std::vector<unsigned char> data(size);
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::read(fd, data.data() + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("cannot read");
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return data;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::string temp = fmt::format("{}/.{}.XXXXXX", dir.string(), path.filename().string());
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) throw OutputError(fmt::format("{}: cannot write: {}", path.string(), std::strerror(errno)));
  const char* p = content.data();
  std::size_t left = content.size();
  bool ok = true;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = false;
      break;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  const int saved = errno;
  ok = ok && ::fsync(fd) == 0;
  ok = (::close(fd) == 0) && ok;
  // mkstemp creates 0600; give the file the usual permissions for a document.
  ok = ok && ::chmod(temp.c_str(), 0644) == 0;
  if (!ok || std::rename(temp.c_str(), path.c_str()) != 0) {
    const int err = ok ? errno : saved;
    std::remove(temp.c_str());
    throw OutputError(fmt::format("{}: cannot write: {}", path.string(), std::strerror(err)));
  }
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

}  // namespace marionette
