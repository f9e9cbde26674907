// The marionette program, run as a child process (its path from MARIONETTE_BIN, which CTest sets): exit
// codes, messages, and the JSON of info and pose.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bvh/bvh_test_support.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/io/errors.hpp"
#include "marionette/io/file.hpp"
#include "support/program.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

using testing::Result;
using testing::TempDir;
Result run(const std::vector<std::string>& args) { return testing::run_marionette(args); }

json parse_json(const Result& r) {
  json j = json::parse(r.out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << "stdout is not JSON: " << r.out.substr(0, 200);
  return j;
}

Eigen::Vector3d point(const json& p) { return {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()}; }

// A small valid file (3 frames) for checks that need the program to load something.
const std::string kSmall = MARIONETTE_TEST_DATA_DIR "/bvh_valid/multi_root.bvh";

// Two joints and an End Site, positions easy to work out by hand (see Pose).
constexpr std::string_view kTwoJoints =
    "HIERARCHY\n"
    "ROOT Root\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
    "\tJOINT Child\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 1 Xrotation\n"
    "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 5 0\n\t\t}\n\t}\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.5\n"
    "1 2 3 0 0 0 0\n"
    "3 2 3 90 0 0 90\n";

TEST(Cli, HelpExitsZero) {
  const Result r = run({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("pose"), std::string::npos);
}

TEST(Cli, UsageErrorsExitTwo) {
  const std::vector<std::vector<std::string>> cases = {
      {},                                // no subcommand
      {"dance", "builtin:"},             // unknown subcommand
      {"info", "builtin:", "--bogus"},   // unknown option
      {"info"},                          // missing FILE
      {"pose", "builtin:"},              // missing --frames
      {"pose", "builtin:", "--frames"},  // --frames without its value
      {"convert", "builtin:"},           // missing OUT
      {"pose", "builtin:", "--frames", "0", "--clip", "x"},
      {"pose", kSmall, "--frames", "0", "--clip", "1"},  // a BVH file has one clip
      {"convert", "builtin:", "out.txt"},                // OUT must end in .bvh
  };
  for (const auto& args : cases) {
    const Result r = run(args);
    std::string joined;
    for (const std::string& a : args) joined += a + " ";
    EXPECT_EQ(r.code, 2) << joined << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << joined;
  }
}

// Every command that plays a clip takes --clip as an index or a name, with one message for neither.
TEST(Cli, ClipByIndexOrNameWithOneMessage) {
  const Result by_index = run({"pose", kSmall, "--frames", "1", "--clip", "0"});
  ASSERT_EQ(by_index.code, 0) << by_index.err;
  const Result by_name = run({"pose", kSmall, "--frames", "1", "--clip", "multi_root"});  // a BVH clip: its stem
  ASSERT_EQ(by_name.code, 0) << by_name.err;
  EXPECT_EQ(by_name.out, by_index.out);
  const TempDir dir;
  const std::string bvh_message =
      "marionette: --clip: expected a clip index 0..0 or a clip name (\"multi_root\"), found \"1\"\n";
  EXPECT_EQ(run({"pose", kSmall, "--frames", "0", "--clip", "1"}).err, bvh_message);
  EXPECT_EQ(run({"convert", kSmall, (dir / "o.bvh").string(), "--clip", "1"}).err, bvh_message);
  const std::string builtin_message =
      "marionette: --clip: expected a clip index 0..0 or a clip name (\"walk\"), found \"run\"\n";
  EXPECT_EQ(run({"skin", "builtin:", "--clip", "run", "--time", "0", "--out", (dir / "o.obj").string()}).err,
            builtin_message);
  EXPECT_EQ(run({"render", "builtin:", "--clip", "run", "--out", (dir / "o.png").string()}).err, builtin_message);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

// Each command that writes a file names the endings it takes, in one form.
TEST(Cli, OutputEndingsWithOneMessage) {
  const TempDir dir;
  const std::string out = (dir / "o.txt").string();
  const auto message = [&](const std::string& option, const std::string& endings) {
    return fmt::format("marionette: {}: expected a file ending in {}, found \"{}\"\n", option, endings, out);
  };
  EXPECT_EQ(run({"convert", kSmall, out}).err, message("OUT", ".bvh or .glb"));
  EXPECT_EQ(run({"skin", "builtin:", "--time", "0", "--out", out}).err, message("--out", ".obj, .ply or .f32"));
  EXPECT_EQ(run({"render", "builtin:", "--out", out}).err, message("--out", ".png"));
  EXPECT_EQ(run({"ik", kSmall, "--target", "Hips=0,0,0", "--out", out}).err, message("--out", ".bvh"));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(Cli, BadFramesValuesExitTwo) {
  // A small file (3 frames) keeps this quick: the frames are checked after loading.
  const std::string small = kSmall;
  for (const char* frames : {"abc", "-1", "3", "2.5", "1,,2", "", "0,", "nan", "inf", "1e400", "0x1", " 1", "+1"}) {
    const Result r = run({"pose", small, "--frames", frames});
    EXPECT_EQ(r.code, 2) << "--frames \"" << frames << "\": " << r.err;
    EXPECT_TRUE(r.out.empty()) << frames;
  }
  EXPECT_EQ(run({"pose", small, "--frames", "0,2,x"}).err,
            "marionette: --frames: expected frame numbers from 0 to 2, found \"x\"\n");
}

TEST(Cli, MalformedFileExitsOneWithItsLocation) {
  const fs::path bad = testing::test_data("bvh_malformed/offset_not_a_number.bvh");
  const std::string expected = read_file(testing::test_data("bvh_malformed/offset_not_a_number.expected"));
  for (const char* command : {"info", "pose", "convert"}) {
    std::vector<std::string> args = {command, bad.string()};
    if (std::string(command) == "pose") args.insert(args.end(), {"--frames", "0"});
    const TempDir dir;
    if (std::string(command) == "convert") args.push_back((dir / "out.bvh").string());
    const Result r = run(args);
    EXPECT_EQ(r.code, 1) << command;
    EXPECT_EQ(r.err, bad.string() + ":" + expected) << command;  // FILE:LINE:COL: expected X, found Y
    EXPECT_TRUE(r.out.empty()) << command;
    EXPECT_TRUE(fs::is_empty(dir.path())) << command;
  }
}

TEST(Cli, UnreadableInputsExitOne) {
  const TempDir dir;
  Result r = run({"info", (dir / "missing.bvh").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, (dir / "missing.bvh").string() + ": cannot open: No such file or directory\n");
  write_file_atomically(dir / "notes.txt", "hello");
  r = run({"info", (dir / "notes.txt").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("expected a file ending in .bvh"), std::string::npos) << r.err;
}

TEST(Cli, FailedWritesExitFour) {
  const TempDir dir;
  const fs::path missing = dir / "no" / "such" / "dir.bvh";
  Result r = run({"convert", kSmall, missing.string()});
  EXPECT_EQ(r.code, exit_code::kOutputFailed);
  EXPECT_EQ(r.err, missing.string() + ": cannot write: No such file or directory\n");
  // A result that stdout cannot take (a full disk) is a failed write too, not a silent success.
  const pid_t pid = testing::spawn(testing::marionette_command({"info", kSmall, "--json"}), {}, "/dev/full",
                                   dir / "err", {.timeout_s = 60});
  ASSERT_GT(pid, 0);
  EXPECT_EQ(testing::wait_for(pid), exit_code::kOutputFailed);
  EXPECT_EQ(read_file(dir / "err"), "stdout: cannot write: No space left on device\n");
}

// Running out of memory is no fault of the input or the options: an internal error, exit 3, with a message.
TEST(Cli, OutOfMemoryIsAnInternalError) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit allows";
#else
  // 200 million vertices, gigabytes of them, in 256 MiB of address space (enough to start with FFmpeg's
  // libraries mapped, for capture): the mesh fails to grow soon.
  const Result r = testing::run_marionette({"bench", "skin", "--synthetic", "200000000", "--seconds", "0"},
                                           {.timeout_s = 60, .max_address_space = rlim_t{256} << 20});
  EXPECT_EQ(r.code, exit_code::kInternalError) << r.err;
  EXPECT_EQ(r.err.rfind("marionette: internal error (out of memory, or a bug: please report it): ", 0), 0u) << r.err;
  EXPECT_TRUE(r.out.empty());
#endif
}

// builtin: is loaded twice only (it takes seconds in a Debug build): a pose, and a conversion whose output the
// other checks read.
TEST(Cli, BuiltinPoseKeysAndConversion) {
  const std::vector<std::string> pose_args = {"--frames", "0,10,30.5,010,66,0.50"};
  std::vector<std::string> args = {"pose", "builtin:"};
  args.insert(args.end(), pose_args.begin(), pose_args.end());
  const Result r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const json j = parse_json(r);
  EXPECT_EQ(j.at("frame_count"), 67);
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.at("frames").items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"0", "10", "30.5", "010", "66", "0.50"}));  // as given, in order
  const std::size_t joints = j.at("joints").size();
  EXPECT_EQ(joints, 22u);
  EXPECT_EQ(j.at("joints").at(0), "Hips");
  for (const auto& [key, positions] : j.at("frames").items()) {
    ASSERT_EQ(positions.size(), joints) << key;
    for (const json& p : positions) ASSERT_EQ(p.size(), 3u);
  }
  EXPECT_EQ(j.at("frames").at("10"), j.at("frames").at("010"));  // the same frame, two keys
  EXPECT_NE(j.at("frames").at("0"), j.at("frames").at("10"));

  // builtin: as a BVH file poses the same, to the last bit.
  const TempDir dir;
  const fs::path out = dir / "builtin.bvh";
  const Result converted = run({"convert", "builtin:", out.string()});
  ASSERT_EQ(converted.code, 0) << converted.err;
  args = {"pose", out.string()};
  args.insert(args.end(), pose_args.begin(), pose_args.end());
  const json again = parse_json(run(args));
  EXPECT_EQ(again.at("joints"), j.at("joints"));
  EXPECT_EQ(again.at("frames"), j.at("frames"));
  const json info = parse_json(run({"info", out.string(), "--json"}));
  EXPECT_EQ(info.at("joints"), 22);
  EXPECT_EQ(info.at("end_sites"), 5);
  EXPECT_EQ(info.at("clips").at(0).at("frames"), 67);
}

TEST(Cli, PosePositionsWorkedOutByHand) {
  const TempDir dir;
  const fs::path path = dir / "two.bvh";
  write_file_atomically(path, kTwoJoints);
  const Result r = run({"pose", path.string(), "--frames", "0,1,0.5", "--end-sites"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse_json(r);
  EXPECT_EQ(j.at("joints"), json({"Root", "Child", "Child_End"}));
  EXPECT_EQ(j.at("frame_time"), 0.5);
  const auto near = [](const json& p, Eigen::Vector3d expected) { return (point(p) - expected).norm() < 1e-9; };
  const json& f0 = j.at("frames").at("0");
  EXPECT_TRUE(near(f0.at(0), {1, 2, 3}));
  EXPECT_TRUE(near(f0.at(1), {1, 12, 3}));
  EXPECT_TRUE(near(f0.at(2), {1, 17, 3}));
  // Frame 1: root at (3,2,3) turned 90 degrees about z; the child turned 90 about x on top of that.
  const json& f1 = j.at("frames").at("1");
  EXPECT_TRUE(near(f1.at(0), {3, 2, 3}));
  EXPECT_TRUE(near(f1.at(1), {-7, 2, 3}));  // Rz(90) (0,10,0) = (-10,0,0)
  EXPECT_TRUE(near(f1.at(2), {-7, 2, 8}));  // Rz(90) Rx(90) (0,5,0) = (0,0,5)
  // Halfway: translation halfway, rotations halfway along the arc (45 degrees each).
  const json& half = j.at("frames").at("0.5");
  const double h = std::sqrt(0.5);
  EXPECT_TRUE(near(half.at(0), {2, 2, 3}));
  EXPECT_TRUE(near(half.at(1), {2 - 10 * h, 2 + 10 * h, 3}));
  EXPECT_TRUE(near(half.at(2), {2 - 10 * h - 5 * h * h, 2 + 10 * h + 5 * h * h, 3 + 5 * h}));
}

TEST(Cli, EndSitesAddNamesEndingInEnd) {
  // Hips > Spine > (JOINT Site), Hips > Leg > (End Site, JOINT Site), and a root named Site.
  const std::string path = testing::test_data("bvh_valid/joint_site_end_sites.bvh").string();
  const Result plain = run({"pose", path, "--frames", "0,1"});
  const Result with = run({"pose", path, "--frames", "0,1", "--end-sites"});
  ASSERT_EQ(plain.code, 0) << plain.err;
  ASSERT_EQ(with.code, 0) << with.err;
  const json a = parse_json(plain), b = parse_json(with);
  EXPECT_EQ(a.at("joints"), json({"Hips", "Spine", "Leg", "Site"}));
  // Each joint's tips follow its child joints, in file order.
  EXPECT_EQ(b.at("joints"), json({"Hips", "Spine", "Spine_End", "Leg", "Leg_End", "Leg_End", "Site"}));
  for (const char* frame : {"0", "1"}) {
    const json& with_tips = b.at("frames").at(frame);
    const json& joints_only = a.at("frames").at(frame);
    ASSERT_EQ(with_tips.size(), 7u);
    // The joints' positions are the same with or without the tips.
    EXPECT_EQ(with_tips.at(0), joints_only.at(0));
    EXPECT_EQ(with_tips.at(1), joints_only.at(1));
    EXPECT_EQ(with_tips.at(3), joints_only.at(2));
    EXPECT_EQ(with_tips.at(6), joints_only.at(3));
  }
  // Each tip lies its OFFSET's length from its joint, whatever the joint's rotation.
  const json& f0 = b.at("frames").at("0");
  EXPECT_NEAR((point(f0.at(2)) - point(f0.at(1))).norm(), 20.0, 1e-12);
  EXPECT_NEAR((point(f0.at(4)) - point(f0.at(3))).norm(), 40.0, 1e-12);
  EXPECT_NEAR((point(f0.at(5)) - point(f0.at(3))).norm(), std::hypot(45.0, 5.0), 1e-12);
}

TEST(Cli, NormalizedFrameZero) {
  for (const char* name : {"multi_root.bvh", "joint_site_end_sites.bvh", "crlf_channel_orders.bvh"}) {
    SCOPED_TRACE(name);
    const std::string path = testing::test_data(std::string("bvh_valid/") + name).string();
    const Result n = run({"pose", path, "--frames", "0,1", "--end-sites", "--normalized"});
    const Result raw = run({"pose", path, "--frames", "0,1", "--end-sites"});
    ASSERT_EQ(n.code, 0) << n.err;
    ASSERT_EQ(raw.code, 0) << raw.err;
    const json jn = parse_json(n), jr = parse_json(raw);
    Eigen::AlignedBox3d box;
    for (const json& p : jn.at("frames").at("0")) box.extend(point(p));
    const double longest = box.sizes().maxCoeff();
    EXPECT_GE(longest, 1.0);
    EXPECT_LT(longest, 10.0);
    EXPECT_NEAR(box.min().y(), 0.0, 1e-9);
    EXPECT_NEAR(box.center().x(), 0.0, 1e-9);
    EXPECT_NEAR(box.center().z(), 0.0, 1e-9);
    // One similarity for every frame, fixed at frame 0: p' = s p + t, s a power of ten.
    const Eigen::Vector3d a0 = point(jr["frames"]["0"][0]), b0 = point(jr["frames"]["0"][1]);
    const double s = (point(jn["frames"]["0"][1]) - point(jn["frames"]["0"][0])).norm() / (b0 - a0).norm();
    EXPECT_NEAR(std::log10(s), std::round(std::log10(s)), 1e-9);
    const Eigen::Vector3d t = point(jn["frames"]["0"][0]) - s * a0;
    for (std::size_t i = 0; i < jr["frames"]["1"].size(); ++i)
      EXPECT_LT((point(jn["frames"]["1"][i]) - (s * point(jr["frames"]["1"][i]) + t)).norm(), 1e-9) << i;
  }
}

TEST(Cli, WarningsGoToStderrAndJsonStaysClean) {
  const fs::path path = testing::test_data("bvh_valid/names_and_braces.bvh");
  const Result r = run({"pose", path.string(), "--frames", "0"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err,
            path.string() + ":18:11: warning: joint name \"Left Upper Arm\" repeats; renamed \"Left Upper Arm_2\"\n");
  const json j = parse_json(r);
  EXPECT_EQ(j.at("joints").at(0), "mixamorig:Hips");
  EXPECT_EQ(j.at("joints").at(3), "Left Upper Arm_2");
}

TEST(Cli, ConvertBvhToBvhReadsBackEqual) {
  const TempDir dir;
  for (const char* name : {"multi_root", "joint_site_end_sites", "crlf_channel_orders", "cr_only_numbers"}) {
    const fs::path in = testing::test_data(std::string("bvh_valid/") + name + ".bvh");
    const fs::path out = dir / (std::string(name) + ".bvh");
    const Result r = run({"convert", in.string(), out.string()});
    ASSERT_EQ(r.code, 0) << name << ": " << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_TRUE(testing::same_bvh(read_bvh(out), read_bvh(in))) << name;
  }
  // Converting again over the same output replaces it; nothing else is left in the folder.
  const fs::path out = dir / "multi_root.bvh";
  ASSERT_EQ(run({"convert", testing::test_data("bvh_valid/crlf_channel_orders.bvh").string(), out.string()}).code, 0);
  EXPECT_TRUE(testing::same_bvh(read_bvh(out), read_bvh(testing::test_data("bvh_valid/crlf_channel_orders.bvh"))));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 4);
}

TEST(Cli, InfoJsonFields) {
  const fs::path path = testing::test_data("bvh_valid/multi_root.bvh");
  const Result r = run({"info", path.string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse_json(r);
  EXPECT_EQ(j.at("source"), path.string());
  EXPECT_EQ(j.at("roots"), json({"Body", "Prop", "Camera"}));
  EXPECT_EQ(j.at("joints"), 4);
  EXPECT_EQ(j.at("end_sites"), 1);
  EXPECT_EQ(j.at("channels"), 12);
  EXPECT_EQ(j.at("euler_orders"), json({{"ZXY", 2}, {"none", 2}}));
  EXPECT_EQ(j.at("height"), 170.0);  // rest pose: y from 0 (Prop) to 170 (Head's tip)
  EXPECT_EQ(j.at("rest_bounds"), json({{"min", {0.0, 0.0, -300.0}}, {"max", {50.0, 170.0, 0.0}}}));
  ASSERT_EQ(j.at("clips").size(), 1u);
  const json& clip = j.at("clips").at(0);
  EXPECT_EQ(clip.at("name"), "multi_root");
  EXPECT_EQ(clip.at("frames"), 3);
  EXPECT_EQ(clip.at("frame_time"), 0.04);
  EXPECT_NEAR(clip.at("fps").get<double>(), 25.0, 1e-12);
  EXPECT_NEAR(clip.at("duration").get<double>(), 0.08, 1e-15);
  // Over the three frames the root goes from y 90 to 91, Prop's y from 0 to 2; the head's tip stays above.
  EXPECT_EQ(clip.at("motion_bounds").at("min").at(1), 0.0);
  ASSERT_EQ(j.at("joint_list").size(), 4u);
  EXPECT_EQ(j.at("joint_list").at(0), json({{"name", "Body"},
                                            {"parent", nullptr},
                                            {"channels", "Xposition Yposition Zposition Zrotation Xrotation Yrotation"},
                                            {"order", "ZXY"}}));
  EXPECT_EQ(j.at("joint_list").at(1).at("parent"), "Body");
  EXPECT_EQ(j.at("joint_list").at(2).at("order"), "none");
  EXPECT_EQ(j.at("joint_list").at(3).at("channels"), "");
}

TEST(Cli, InfoSamplesChannelClipsByFrame) {
  // 3 frames 1e-300 s apart: sampling by time in steps of the frame time, with an epsilon in seconds, would not
  // end.
  const TempDir dir;
  write_file_atomically(dir / "tiny.bvh",
                        "HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 1 Xposition\n}\n"
                        "MOTION\nFrames: 3\nFrame Time: 1e-300\n1\n2\n-3\n");
  const Result r = run({"info", (dir / "tiny.bvh").string(), "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse_json(r);
  EXPECT_NEAR(j.at("clips").at(0).at("fps").get<double>() / 1e300, 1.0, 1e-15);
  EXPECT_EQ(j.at("clips").at(0).at("motion_bounds"), json({{"min", {-3.0, 0.0, 0.0}}, {"max", {2.0, 0.0, 0.0}}}));
}

TEST(Cli, SharedFilePose) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const fs::path boxing = testing::shared_data("bvh/misc/Boxing_Toes.bvh");
  const Result r = run({"pose", boxing.string(), "--frames", "0,3068"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, boxing.string() + ":3199:1: warning: 1 motion row after the 3069 declared by \"Frames:\" ignored\n");
  const json j = parse_json(r);
  EXPECT_EQ(j.at("frame_count"), 3069);
  EXPECT_EQ(j.at("frames").at("0").at(0), json({-6.101614, 91.753342, 50.165031}));  // the root: its position channels
}

// --clip-file puts another file's clips on the character for every command that plays clips: info lists them,
// skin poses with them (walk.fbx is animation only, on arnaud.fbx's skeleton). info also gives FBX units.
TEST(Cli, ClipFileOnInfoAndSkin) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const std::string arnaud = testing::shared_data("skinned/other/ozz_pab/arnaud.fbx").string();
  const std::string walk = testing::shared_data("skinned/other/ozz_pab/walk.fbx").string();
  const Result info = run({"info", arnaud, "--clip-file", walk, "--json"});
  ASSERT_EQ(info.code, 0) << info.err;
  const json description = parse_json(info);
  EXPECT_EQ(description.at("unit_scale_factor"), 1.0);  // arnaud.fbx is in centimetres
  const json clips = description.at("clips");
  ASSERT_EQ(clips.size(), 1u);
  EXPECT_EQ(clips.at(0).at("name"), "walk");
  EXPECT_GT(clips.at(0).at("duration").get<double>(), 0.5);

  const TempDir dir;
  const auto skinned = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args = {"skin", arnaud, "--time", "0.5", "--out", (dir / "out.f32").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = run(args);
    EXPECT_EQ(r.code, 0) << r.err;
    std::ifstream in(dir / "out.f32", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string own = skinned({}), walking = skinned({"--clip-file", walk});
  EXPECT_EQ(own.size(), walking.size());
  EXPECT_NE(own, walking);
  EXPECT_EQ(run({"skin", arnaud, "--time", "0", "--clip-file", (dir / "none.fbx").string(), "--out",
                 (dir / "x.obj").string()})
                .code,
            1);
}

}  // namespace
}  // namespace marionette
