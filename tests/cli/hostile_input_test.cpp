// Hostile input from issue 16, each file built here at test time: the program ends every run with exit code
// 1 and a message (never a signal, a hang or exit 3), under `timeout 20` and a 1 GB address-space limit.
#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "marionette/io/file.hpp"
#include "support/hostile_collada.hpp"
#include "support/program.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using testing::Result;
using testing::TempDir;

Result run(const std::vector<std::string>& args) { return testing::run_marionette_bounded(args); }

// A project on `character` with `keys` (JSON text of the array's items).
std::string project(const std::string& character, const std::string& keys, const std::string& length = "1") {
  return fmt::format(R"({{"format": "marionette-keys", "version": 1, "character": "{}", "length": {}, "keys": [{}]}})",
                     character, length, keys);
}

#define EXPECT_BAD_INPUT(result, message)                                  \
  do {                                                                     \
    const Result& r_ = (result);                                           \
    EXPECT_EQ(r_.code, 1) << r_.err;                                       \
    EXPECT_NE(r_.err.find(message), std::string::npos) << r_.err;          \
    EXPECT_EQ(r_.err.find("internal error"), std::string::npos) << r_.err; \
  } while (false)

TEST(HostileInput, FifosFoldersAndDevicesAreRefusedWithoutBlocking) {
  const TempDir dir;
  const fs::path fifo = dir / "pipe.bvh";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_BAD_INPUT(run({"info", fifo.string()}), fifo.string() + ": expected a file, found a FIFO (named pipe)");
  write_file_atomically(dir / "p.json", project("pipe.bvh", ""));
  EXPECT_BAD_INPUT(run({"info", (dir / "p.json").string()}), "expected a file, found a FIFO (named pipe)");
  // A glTF buffer beside the model.
  write_file_atomically(dir / "m.gltf",
                        R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "pipe.bvh", "byteLength": 4}]})");
  EXPECT_BAD_INPUT(run({"info", (dir / "m.gltf").string()}), "buffers[0].uri: expected a regular file");
  EXPECT_BAD_INPUT(run({"info", dir.path().string()}), dir.path().string() + ": expected a file, found a folder");
  fs::create_directory(dir / "folder.bvh");
  EXPECT_BAD_INPUT(run({"info", (dir / "folder.bvh").string()}), "expected a file, found a folder");
  EXPECT_BAD_INPUT(run({"info", "/dev/zero"}), "/dev/zero: expected a file, found a character device");
}

TEST(HostileInput, FilesThatCrashAssimpEndTheImportNotTheProgram) {
  const TempDir dir;
  for (const testing::HostileCollada& file : testing::hostile_collada_files()) {
    write_file_atomically(dir / file.name, file.text);
    EXPECT_BAD_INPUT(run({"info", (dir / file.name).string()}),
                     (dir / file.name).string() + ": expected a COLLADA file that assimp can import, found one that ");
  }
}

TEST(HostileInput, AProjectThatIsItsOwnCharacter) {
  const TempDir dir;
  write_file_atomically(dir / "self.JSON", project("self.JSON", ""));
  EXPECT_BAD_INPUT(run({"info", (dir / "self.JSON").string()}), "character: expected a character file");
  write_file_atomically(dir / "empty.json", project("", ""));
  EXPECT_BAD_INPUT(run({"info", (dir / "empty.json").string()}), "empty.json: character: expected a character file");
}

TEST(HostileInput, NumbersOutOfRangeAreBadInput) {
  const TempDir dir;
  write_file_atomically(dir / "huge.json", project("builtin:", "", "1e999"));
  EXPECT_BAD_INPUT(run({"info", (dir / "huge.json").string()}),
                   (dir / "huge.json").string() + ":1:80: expected a number in the range of a double, found \"1e999\"");
  write_file_atomically(dir / "digits.json", project("builtin:", "", std::string(400, '9')));
  EXPECT_BAD_INPUT(run({"info", (dir / "digits.json").string()}), "expected a number in the range of a double");
  write_file_atomically(dir / "far.json",
                        project("builtin:", R"({"time": 0, "joints": {"Hips": {"translation": [1e308, 0, 0]}}})"));
  EXPECT_BAD_INPUT(run({"info", (dir / "far.json").string()}),
                   "keys[0].joints.Hips.translation: expected a translation");
  write_file_atomically(dir / "limits.json", std::string("{\"joints\": ") + std::string(400, '1') + "}");
  EXPECT_BAD_INPUT(run({"ik", "builtin:", "--limits", (dir / "limits.json").string(), "--target", "Hips=0,0,0", "--out",
                        (dir / "o.bvh").string()}),
                   "limits.json:1:12: expected a number in the range of a double");
}

TEST(HostileInput, ManyKeysAreFastOrRefused) {
  const TempDir dir;
  // 90 000 keys 1 ms apart on the 22-joint built-in character load (the most it may have); 200 000 are refused.
  std::string keys;
  for (int k = 0; k < 90000; ++k) keys += fmt::format("{}{{\"time\": {}}}", k == 0 ? "" : ",", k * 1e-3);
  write_file_atomically(dir / "spaced.json", project("builtin:", keys, "200"));
  const Result spaced = run({"info", (dir / "spaced.json").string()});
  EXPECT_EQ(spaced.code, 0) << spaced.err;
  for (int k = 90000; k < 200000; ++k) keys += fmt::format(",{{\"time\": {}}}", k * 1e-3);
  write_file_atomically(dir / "spaced.json", project("builtin:", keys, "200"));
  EXPECT_BAD_INPUT(run({"info", (dir / "spaced.json").string()}),
                   "keys: expected at most 2000000 joint poses (keys times joints; 90909 keys for 22 joints)");
  keys.clear();
  for (int k = 0; k < 1000000; ++k) keys += k == 0 ? "{\"time\": 0}" : ",{\"time\": 0}";
  write_file_atomically(dir / "stacked.json", project("builtin:", keys));
  EXPECT_BAD_INPUT(run({"info", (dir / "stacked.json").string()}), "keys: expected at most 200000 keys");
}

TEST(HostileInput, AProjectOnALargeSkeletonIsBoundedByItsJointPoses) {
  const TempDir dir;
  std::string bvh = "HIERARCHY\nROOT j\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int j = 1; j < 5001; ++j) bvh += "JOINT j\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  for (int j = 0; j < 5001; ++j) bvh += "}\n";
  write_file_atomically(dir / "tall.bvh", bvh + "MOTION\nFrames: 0\nFrame Time: 0.1\n");
  std::string keys;
  for (int k = 0; k < 20000; ++k) keys += fmt::format("{}{{\"time\": {}}}", k == 0 ? "" : ",", k * 0.01);
  write_file_atomically(dir / "tall.json", project("tall.bvh", keys, "200"));
  EXPECT_BAD_INPUT(run({"info", (dir / "tall.json").string()}), "keys: expected at most 2000000 joint poses");
  // Renaming 5 000 repeats of one name is no longer quadratic either: the BVH on its own loads.
  const Result r = run({"info", (dir / "tall.bvh").string()});
  EXPECT_EQ(r.code, 0) << r.err.substr(0, 300);
}

TEST(HostileInput, OutputThatCannotBeWrittenExitsFourAndLeavesNothing) {
  const TempDir dir;
  const std::string small = MARIONETTE_TEST_DATA_DIR "/bvh_valid/multi_root.bvh";
  // Past RLIMIT_FSIZE: once killed by SIGXFSZ, leaving .out.bvh.XXXXXX behind.
  const Result big =
      testing::run({"prlimit", "--fsize=100", testing::marionette_bin(), "convert", small, (dir / "out.bvh").string()});
  EXPECT_EQ(big.code, 4) << big.err;
  EXPECT_EQ(big.err, (dir / "out.bvh").string() + ": cannot write: File too large\n");
  EXPECT_TRUE(fs::is_empty(dir.path()));
  // A device in the output's place is not replaced by a file.
  fs::create_symlink("/dev/full", dir / "full.glb");
  const Result device = run({"convert", small, (dir / "full.glb").string()});
  EXPECT_EQ(device.code, 4) << device.err;
  EXPECT_NE(device.err.find("expected a regular file to replace, found a character device"), std::string::npos);
  EXPECT_TRUE(fs::is_symlink(dir / "full.glb"));
  // A legal 250-byte name, which the temporary file's 8 more bytes once made too long.
  const fs::path long_name = dir / (std::string(246, 'n') + ".bvh");
  const Result written = run({"convert", small, long_name.string()});
  EXPECT_EQ(written.code, 0) << written.err;
  EXPECT_TRUE(fs::is_regular_file(long_name));
}

TEST(HostileInput, ACourseMeshThatIsNoObjIsBlamedOnItself) {
  const TempDir dir;
  write_file_atomically(dir / "arm.bvh",
                        "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 0\nFrame Time: 0.1\n");
  write_file_atomically(dir / "arm.bvhobj", std::string("\x89PNG\r\n\x1a\n\x01\x02garbage", 16));
  write_file_atomically(dir / "arm.names", "a\n");
  write_file_atomically(dir / "arm.weights", "1 0.0 1\n");
  EXPECT_BAD_INPUT(run({"info", (dir / "arm.bvh").string()}),
                   (dir / "arm.bvhobj").string() + ":1:1: expected an OBJ statement");
}

TEST(HostileInput, ABakedNameWithALineBreakReadsBack) {
  const TempDir dir;
  write_file_atomically(dir / "n.gltf", R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
                                            "nodes": [{"name": "a\nb", "children": [1]}, {"name": "a_b"}]})");
  write_file_atomically(dir / "p.json", project("n.gltf", R"({"time": 0}, {"time": 1})"));
  const Result baked = run({"bake", (dir / "p.json").string(), "--out", (dir / "out.bvh").string()});
  ASSERT_EQ(baked.code, 0) << baked.err;
  EXPECT_NE(baked.err.find("written as \"a_b_2\""), std::string::npos) << baked.err;
  const Result info = run({"info", (dir / "out.bvh").string()});
  EXPECT_EQ(info.code, 0) << info.err;
  EXPECT_NE(info.out.find("a_b_2"), std::string::npos) << info.out;
}

}  // namespace
}  // namespace marionette
