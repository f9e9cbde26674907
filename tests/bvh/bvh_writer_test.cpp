// format_bvh / write_bvh: the exact text, exact round trips, atomic replacement of files.
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "bvh_test_support.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "support/joints.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using testing::same_bits;
using testing::same_bvh;
using C = Channel;

BvhFile round_trip(const BvhFile& f) { return parse_bvh(format_bvh(f.skeleton, f.motion), "round-trip.bvh"); }

using testing::BvhSkeleton;

TEST(BvhWriter, ExactText) {
  BvhSkeleton bvh;
  Skeleton& s = bvh.skeleton;
  bvh.add("Hips", -1, {0, 90.5, -0.0}, {C::Xposition, C::Yposition, C::Zposition, C::Zrotation});
  bvh.add("Leg", 0, {1e-05, -40, 0.1}, {C::Xrotation, C::Yrotation});
  s.add_end_site({1, {0, -3, 0}});
  s.add_end_site({0, {0, 10, 0}});
  bvh.add("Prop", -1, {5, 0, 0}, {});
  ChannelClip m;
  m.frame_time = 1.0 / 30.0;
  m.frame_count = 2;
  m.layout = bvh.layout;
  m.values = {0, 90.25, -0.0, 1.0 / 3.0, 1e-300, 5e-324, 1, 2, 3, 4, 5, 123456789.125};
  EXPECT_EQ(format_bvh(s, m),
            "HIERARCHY\n"
            "ROOT Hips\n"
            "{\n"
            "\tOFFSET 0 90.5 -0\n"
            "\tCHANNELS 4 Xposition Yposition Zposition Zrotation\n"
            "\tJOINT Leg\n"
            "\t{\n"
            "\t\tOFFSET 1e-05 -40 0.1\n"
            "\t\tCHANNELS 2 Xrotation Yrotation\n"
            "\t\tEnd Site\n"
            "\t\t{\n"
            "\t\t\tOFFSET 0 -3 0\n"
            "\t\t}\n"
            "\t}\n"
            "\tEnd Site\n"
            "\t{\n"
            "\t\tOFFSET 0 10 0\n"
            "\t}\n"
            "}\n"
            "ROOT Prop\n"
            "{\n"
            "\tOFFSET 5 0 0\n"
            "\tCHANNELS 0\n"
            "}\n"
            "MOTION\n"
            "Frames: 2\n"
            "Frame Time: 0.03333333333333333\n"
            "0 90.25 -0 0.3333333333333333 1e-300 5e-324\n"
            "1 2 3 4 5 123456789.125\n");
}

TEST(BvhWriter, RoundTripIsExactForHardValues) {
  BvhSkeleton bvh;
  Skeleton& s = bvh.skeleton;
  bvh.add("R", -1, {std::numeric_limits<double>::max(), -std::numeric_limits<double>::denorm_min(), 0.1},
          {C::Xposition, C::Yposition, C::Zposition, C::Xrotation, C::Yrotation, C::Zrotation});
  ChannelClip m;
  m.frame_time = 0.0083333;
  m.frame_count = 3;
  m.layout = bvh.layout;
  m.values = {-0.0,
              0.1,
              1.0 / 3.0,
              2.0 / 3.0,
              1e21,
              1e-7,
              123456789.123456789,
              -9999999.9999999,
              2.2250738585072014e-308,
              4.9e-324,
              1e308,
              0.30000000000000004,
              std::nextafter(1.0, 2.0),
              std::nextafter(1.0, 0.0),
              17.0,
              -17.000001,
              3.14159265358979,
              1e-05};
  BvhFile f;
  f.skeleton = s;
  f.motion = m;
  EXPECT_TRUE(same_bvh(round_trip(f), f));
}

TEST(BvhWriter, RoundTripOfInlineSamples) {
  const std::vector<std::string> samples = {
      // Interleaved channels of every count, several roots, a top-level JOINT.
      "HIERARCHY\nROOT A\n{\nOFFSET 1 2 3\nCHANNELS 6 Zrotation Xposition Yrotation Yposition Xrotation Zposition\n"
      "JOINT B\n{\nOFFSET 0 1 0\nCHANNELS 1 Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n"
      "JOINT C\n{\nOFFSET 0 1 0\nCHANNELS 2 Zposition Xrotation\n}\n}\n"
      "JOINT D\n{\nOFFSET 4 0 0\nCHANNELS 0\nEnd Site\n{\nOFFSET 1 0 0\n}\nEnd Site\n{\nOFFSET 2 0 0\n}\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.5\n1 2 3 4 5 6 7 8 9\n-1 -2 -3 -4 -5 -6 -7 -8 -9\n",
      // End sites interleaved with child joints, converted JOINT Site, a root named Site.
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n"
      "End Site\n{\nOFFSET 9 9 9\n}\n"
      "JOINT B\n{\nOFFSET 0 1 0\nCHANNELS 1 Yrotation\nJOINT Site\n{\nOFFSET 0 2 0\nCHANNELS 0\n}\n}\n"
      "JOINT Site\n{\nOFFSET 0 3 0\nCHANNELS 0\n}\n}\n"
      "ROOT Site\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.5\n1 2 3 4\n",
      // Names with colons, spaces, bytes above 127; repeated names.
      "HIERARCHY\nROOT mixamorig:Hips\n{\nOFFSET 0 0 0\nCHANNELS 0\nJOINT Left Arm\n{\nOFFSET 0 0 0\n}\n"
      "JOINT Left Arm\n{\nOFFSET 0 0 0\n}\nJOINT \xe8\x85\x95\n{\nOFFSET 0 0 0\n}\n}\n"
      "MOTION\nFrames: 0\nFrame Time: 1\n",
      // No channels, several frames.
      "HIERARCHY\nROOT S\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 4\nFrame Time: 1\n\n\n\n\n",
  };
  for (const std::string& text : samples) {
    const BvhFile f = parse_bvh(text, "t.bvh");
    BvhFile back;
    ASSERT_NO_THROW(back = round_trip(f)) << text;
    EXPECT_TRUE(same_bvh(back, f)) << text;
    EXPECT_TRUE(back.warnings.empty());
  }
}

TEST(BvhWriter, NamesEndingInABraceRoundTrip) {
  // The reader takes a trailing "{" as the joint's brace, so the writer must keep such names readable.
  BvhSkeleton bvh;
  Skeleton& s = bvh.skeleton;
  bvh.add("a{", -1, {0, 0, 0}, {C::Xrotation});
  bvh.add("{", 0, {0, 1, 0}, {});
  bvh.add("b {{", 1, {0, 1, 0}, {});
  ChannelClip m;
  m.frame_count = 1;
  m.layout = bvh.layout;
  m.values = {5};
  BvhFile f{s, m, {}};
  BvhFile back;
  ASSERT_NO_THROW(back = round_trip(f)) << format_bvh(s, m);
  EXPECT_TRUE(same_bvh(back, f));
}

TEST(BvhWriter, NamesTheReaderCannotReadBackAreWrittenWithUnderscores) {
  // glTF and FBX names may hold line breaks and other control characters, or blanks at their ends.
  BvhSkeleton bvh;
  Skeleton& s = bvh.skeleton;
  bvh.add("a\nb", -1, {0, 0, 0}, {C::Xrotation});
  bvh.add("a_b", 0, {0, 1, 0}, {});  // what the first would become: it stays, the first moves on
  bvh.add(" tab\t", 1, {0, 1, 0}, {});
  bvh.add("", 2, {0, 1, 0}, {});
  bvh.add("x\r\x7f", 3, {0, 1, 0}, {});
  bvh.add("Left Arm", 4, {0, 1, 0}, {});  // inner blanks read back as they are
  ChannelClip m;
  m.frame_count = 1;
  m.layout = bvh.layout;
  m.values = {5};
  std::vector<std::string> warnings;
  const BvhFile back = parse_bvh(format_bvh(s, m, &warnings), "names.bvh");
  std::vector<std::string> names;
  for (const Joint& j : back.skeleton.joints()) names.push_back(j.name);
  EXPECT_EQ(names, (std::vector<std::string>{"a_b_2", "a_b", "_tab_", "_", "x__", "Left Arm"}));
  EXPECT_TRUE(back.warnings.empty());
  ASSERT_EQ(warnings.size(), 4u);
  EXPECT_EQ(warnings[0], "warning: joint name \"a\\nb\" cannot be written to BVH as it is; written as \"a_b_2\"");
  EXPECT_EQ(back.motion.values, m.values);
}

TEST(BvhWriter, RoundTripOfTheValidSamples) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(testing::test_data("bvh_valid"))) {
    if (entry.path().extension() != ".bvh") continue;
    SCOPED_TRACE(entry.path().string());
    const BvhFile f = read_bvh(entry.path());
    EXPECT_TRUE(same_bvh(round_trip(f), f));
    ++count;
  }
  EXPECT_GE(count, 5);
}

TEST(BvhWriter, RejectsMotionThatDoesNotMatchTheSkeleton) {
  BvhSkeleton bvh;
  bvh.add("R", -1, {0, 0, 0}, {C::Xrotation, C::Yrotation});
  ChannelClip m;
  m.frame_count = 1;
  m.layout = ChannelLayout({{C::Xrotation, C::Yrotation}, {C::Zrotation}});
  m.values = {1, 2, 3};
  EXPECT_THROW(format_bvh(bvh.skeleton, m), std::invalid_argument);  // a layout of two joints for one
  m.layout = bvh.layout;
  EXPECT_THROW(format_bvh(bvh.skeleton, m), std::invalid_argument);  // 3 values for 1 x 2
}

// A fresh folder under the system temp folder, removed afterwards.
class BvhWriteFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "marionette-io-test-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  static BvhFile sample() {
    return parse_bvh(
        "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n}\n"
        "MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n4 5 6\n",
        "sample.bvh");
  }

  fs::path dir_;
};

TEST_F(BvhWriteFile, WritesAFileThatReadsBackEqual) {
  const BvhFile f = sample();
  const fs::path path = dir_ / "out.bvh";
  write_bvh(path, f.skeleton, f.motion);
  EXPECT_TRUE(same_bvh(read_bvh(path), f));
  EXPECT_EQ(read_file(path), format_bvh(f.skeleton, f.motion));
  EXPECT_EQ(listing(), std::vector<std::string>{"out.bvh"});  // no temporary left
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST_F(BvhWriteFile, ReplacesAnExistingFile) {
  const fs::path path = dir_ / "out.bvh";
  write_file_atomically(path, std::string(100000, 'x'));
  const BvhFile f = sample();
  write_bvh(path, f.skeleton, f.motion);
  EXPECT_EQ(read_file(path), format_bvh(f.skeleton, f.motion));
  EXPECT_EQ(listing(), std::vector<std::string>{"out.bvh"});
}

TEST_F(BvhWriteFile, MissingFolderThrowsAndLeavesNothing) {
  const BvhFile f = sample();
  const fs::path path = dir_ / "missing" / "out.bvh";
  try {
    write_bvh(path, f.skeleton, f.motion);
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": cannot write: No such file or directory");
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(listing().empty());
}

TEST_F(BvhWriteFile, FolderInTheWayThrowsAndLeavesNoTemporary) {
  // The rename fails (a non-empty folder has the name): the temporary must be removed, the folder kept.
  const fs::path path = dir_ / "out.bvh";
  fs::create_directory(path);
  write_file_atomically(path / "keep", "k");
  const BvhFile f = sample();
  EXPECT_THROW(write_bvh(path, f.skeleton, f.motion), OutputError);
  EXPECT_EQ(listing(), std::vector<std::string>{"out.bvh"});
  EXPECT_TRUE(fs::is_directory(path));
  EXPECT_EQ(read_file(path / "keep"), "k");
}

TEST_F(BvhWriteFile, RelativePathWritesIntoTheCurrentFolder) {
  const fs::path previous = fs::current_path();
  fs::current_path(dir_);
  const BvhFile f = sample();
  write_bvh("relative.bvh", f.skeleton, f.motion);
  fs::current_path(previous);
  EXPECT_TRUE(same_bvh(read_bvh(dir_ / "relative.bvh"), f));
  EXPECT_EQ(listing(), std::vector<std::string>{"relative.bvh"});
}

// Every shared BVH reads back equal after writing; of the 145 locomotion clips, every 24th.
TEST(BvhWriterSharedData, RoundTripOfEverySharedFile) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(testing::shared_data("bvh")))
    if (entry.path().extension() == ".bvh") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  int locomotion = 0, checked = 0;
  for (const fs::path& path : files) {
    if (path.parent_path().filename() == "bandai-locomotion" && locomotion++ % 24 != 0) continue;
    SCOPED_TRACE(path.string());
    const BvhFile f = read_bvh(path);
    EXPECT_TRUE(same_bvh(round_trip(f), f));
    ++checked;
  }
  EXPECT_GE(checked, 19);
}

}  // namespace
}  // namespace marionette
