// read_file and write_file_atomically on what is no regular file, past size limits and past RLIMIT_FSIZE.
#include "marionette/io/file.hpp"

#include <sys/resource.h>
#include <sys/stat.h>

#include <csignal>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "marionette/io/input_error.hpp"
#include "support/program.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

template <class Error, class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(ReadFile, RefusesWhatIsNoRegularFileWithoutOpeningIt) {
  const TempDir dir;
  const fs::path fifo = dir / "pipe.bvh";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opening a FIFO without a writer would block for ever.
  EXPECT_EQ(error_of<InputError>([&] { read_file(fifo); }),
            fifo.string() + ": expected a file, found a FIFO (named pipe)");
  EXPECT_EQ(error_of<InputError>([&] { read_file(dir.path()); }),
            dir.path().string() + ": expected a file, found a folder");
  // Devices used to be read up to the size cap.
  EXPECT_EQ(error_of<InputError>([&] { read_file("/dev/zero"); }),
            "/dev/zero: expected a file, found a character device");
  EXPECT_EQ(error_of<InputError>([&] { require_readable_file(fifo); }),
            fifo.string() + ": expected a file, found a FIFO (named pipe)");
  EXPECT_EQ(describe_non_regular_file(fifo), "a FIFO (named pipe)");
  EXPECT_EQ(describe_non_regular_file(dir / "missing"), "");
}

TEST(ListFolder, KeepsTheRegularFilesWantedSortedAndBoundsTheCount) {
  const TempDir dir;
  for (const char* name : {"c.png", "a.png", "b.txt"}) write_file_atomically(dir / name, "x");
  fs::create_directory(dir / "d.png");  // a folder is no file, whatever its name
  ASSERT_EQ(::mkfifo((dir / "e.png").c_str(), 0600), 0);
  const auto png = [](const fs::path& p) { return p.extension() == ".png"; };
  EXPECT_EQ(list_folder(dir.path(), png, 10, "images", "images"),
            (std::vector<fs::path>{dir / "a.png", dir / "c.png"}));
  EXPECT_EQ(error_of<InputError>([&] { list_folder(dir.path(), png, 1, "images", "images"); }),
            dir.path().string() + ": expected at most 1 images, found more");
  EXPECT_EQ(error_of<InputError>([&] {
              list_folder(
                  dir.path(), [](const fs::path&) { return false; }, 10, "clips", "clip files");
            }),
            dir.path().string() + ": expected clip files, found none");
  EXPECT_NE(error_of<InputError>([&] {
              list_folder(dir / "missing", png, 10, "images", "images");
            }).find("missing: cannot list the folder: "),
            std::string::npos);
}

TEST(ReadFile, TheSizeLimitIsCheckedBeforeReading) {
  const TempDir dir;
  write_file_atomically(dir / "a.txt", std::string(100, 'a'));
  EXPECT_EQ(read_file(dir / "a.txt", 100), std::string(100, 'a'));
  EXPECT_EQ(error_of<InputError>([&] { read_file(dir / "a.txt", 99); }),
            (dir / "a.txt").string() + ": expected a file of at most 99 bytes, found a larger one");
  // Files whose size stat does not know (/proc) are still read whole.
  EXPECT_NE(read_file("/proc/self/status").find("Name:"), std::string::npos);
}

TEST(WriteFile, DoesNotReplaceWhatIsNoRegularFile) {
  const TempDir dir;
  const fs::path fifo = dir / "out.bvh";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error_of<OutputError>([&] { write_file_atomically(fifo, "x"); }),
            fifo.string() + ": cannot write: expected a regular file to replace, found a FIFO (named pipe)");
  EXPECT_TRUE(fs::is_fifo(fifo));
  // A name that leads to a device (full.glb -> /dev/full) keeps its link.
  const fs::path device = dir / "full.glb";
  fs::create_symlink("/dev/full", device);
  EXPECT_EQ(error_of<OutputError>([&] { write_file_atomically(device, "x"); }),
            device.string() + ": cannot write: expected a regular file to replace, found a character device");
  EXPECT_TRUE(fs::is_symlink(device));
  fs::create_directory(dir / "folder.bvh");
  EXPECT_EQ(error_of<OutputError>([&] { write_file_atomically(dir / "folder.bvh", "x"); }),
            (dir / "folder.bvh").string() + ": cannot write: expected a regular file to replace, found a folder");
  EXPECT_EQ(listing(dir.path()), (std::vector<std::string>{"folder.bvh", "full.glb", "out.bvh"}));
}

TEST(WriteFile, ANameOfNameMaxBytesWorks) {
  const TempDir dir;
  // The temporary name adds 8 bytes; it is shortened instead of failing with ENAMETOOLONG.
  for (const std::size_t length : {247u, 250u, 255u}) {
    const fs::path path = dir / (std::string(length - 4, 'n') + ".bvh");
    write_file_atomically(path, "content");
    EXPECT_EQ(read_file(path), "content") << length;
    fs::remove(path);
  }
  EXPECT_TRUE(listing(dir.path()).empty());
}

TEST(WriteFile, AWritePastTheFileSizeLimitFailsAndLeavesNothing) {
  const TempDir dir;
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);  // as main does
  rlimit small = saved;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string message =
      error_of<OutputError>([&] { write_file_atomically(dir / "big.bvh", std::string(100000, 'x')); });
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous);
  EXPECT_EQ(message, (dir / "big.bvh").string() + ": cannot write: File too large");
  EXPECT_TRUE(listing(dir.path()).empty());  // no .big.bvh.XXXXXX left behind
}

std::string regular_file_error(const fs::path& path, std::size_t size) {
  return testing::input_error_of([&] { read_regular_file(path, size); });
}

TEST(ReadRegularFile, ReadsAFileOfTheGivenSize) {
  const TempDir dir;
  write_file_atomically(dir / "f.bin", std::string("\0\1\2", 3));
  EXPECT_EQ(read_regular_file(dir / "f.bin", 3), (std::vector<unsigned char>{0, 1, 2}));
  EXPECT_EQ(regular_file_error(dir / "f.bin", 4),
            (dir / "f.bin").string() + ": expected a file of 4 bytes, found one of another size");
}

TEST(ReadRegularFile, RefusesFifosFoldersAndDevicesWithoutBlocking) {
  const TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  EXPECT_EQ(regular_file_error(dir / "fifo", 1),
            (dir / "fifo").string() + ": expected a file, found a FIFO (named pipe)");
  EXPECT_NE(regular_file_error(dir.path(), 1), testing::kNoError);
  EXPECT_EQ(regular_file_error("/dev/zero", 1), "/dev/zero: expected a file, found a character device");
  EXPECT_NE(regular_file_error(dir / "missing", 1).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace marionette
