#include "marionette/io/file.hpp"

#include <sys/stat.h>

#include <string>

#include <gtest/gtest.h>

#include "marionette/io/input_error.hpp"
#include "support/program.hpp"

namespace marionette {
namespace {

using testing::TempDir;

std::string error_of(const std::filesystem::path& path, std::size_t size) {
  try {
    read_regular_file(path, size);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ReadRegularFile, ReadsAFileOfTheGivenSize) {
  const TempDir dir;
  write_file_atomically(dir / "f.bin", std::string("\0\1\2", 3));
  EXPECT_EQ(read_regular_file(dir / "f.bin", 3), (std::vector<unsigned char>{0, 1, 2}));
  EXPECT_EQ(error_of(dir / "f.bin", 4),
            (dir / "f.bin").string() + ": expected a file of 4 bytes, found one of another size");
}

TEST(ReadRegularFile, RefusesFifosFoldersAndDevicesWithoutBlocking) {
  const TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  EXPECT_EQ(error_of(dir / "fifo", 1),
            (dir / "fifo").string() + ": expected a regular file, found another kind of file");
  EXPECT_NE(error_of(dir.path(), 1), "");
  EXPECT_EQ(error_of("/dev/zero", 1), "/dev/zero: expected a regular file, found another kind of file");
  EXPECT_NE(error_of(dir / "missing", 1).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace marionette
