// `marionette info --humanoid` and `marionette retarget`, run as child processes.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "marionette/bvh/bvh.hpp"
#include "marionette/io/errors.hpp"
#include "marionette/io/file.hpp"
#include "support/program.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

using json = nlohmann::ordered_json;
using testing::Result;

Result run(const std::vector<std::string>& args) { return testing::run_marionette(args); }
std::string data(const std::string& relative) { return testing::shared_data(relative).string(); }

TEST(InfoHumanoid, PrintsTheMapAsTheMapFileWithTheRolesLeftEmpty) {
  const Result r = run({"info", "builtin:", "--humanoid", "--json"});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["roles"]["hips"], "Hips");
  EXPECT_EQ(out["roles"]["spine"], json({"Spine", "Spine1", "Spine2"}));
  EXPECT_EQ(out["roles"]["right_toes"], "RightToeBase");
  EXPECT_TRUE(out["unfilled"].empty());
  EXPECT_TRUE(out["missing_core"].empty());
}

TEST(InfoHumanoid, ANonHumanoidListsWhatIsMissing) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const Result r = run({"info", data("skinned/gltf/Fox/Fox.glb"), "--humanoid"});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  EXPECT_NE(r.out.find("humanoid:   no, missing left_upper_leg, left_lower_leg, right_upper_leg, right_lower_leg"),
            std::string::npos)
      << r.out;
}

TEST(RetargetCli, WritesTheTargetSkeletonWithTheNewMotionAsBvh) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::TempDir dir;
  const std::string out = (dir / "walk.bvh").string();
  const Result r =
      run({"retarget", data("bvh/bandai-locomotion/dataset-2_walk_normal_001.bvh"), "--to", "builtin:", "--out", out});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary["frames"], 273);
  EXPECT_TRUE(summary["planted"].get<bool>());
  EXPECT_GT(summary["contact_frames"][0].get<int>(), 50);
  const BvhFile written = read_bvh(out);
  EXPECT_EQ(written.skeleton.joint_count(), 22);
  EXPECT_EQ(written.skeleton.joint(0).name, "Hips");
  EXPECT_EQ(written.motion.frame_count, 273);
}

TEST(RetargetCli, WritesTheTargetCharacterWithItsSkinAsGlb) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::TempDir dir;
  const std::string out = (dir / "cesium.glb").string();
  const Result r = run(
      {"retarget", "builtin:", "--to", data("skinned/gltf/CesiumMan/cesium_man.gltf"), "--out", out, "--no-contacts"});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  EXPECT_FALSE(json::parse(r.out)["planted"].get<bool>());
  const Result info = run({"info", out, "--json"});
  ASSERT_EQ(info.code, exit_code::kDone) << info.err;
  const json described = json::parse(info.out);
  EXPECT_EQ(described["meshes"], 1);
  ASSERT_EQ(described["clips"].size(), 1u);
  EXPECT_EQ(described["clips"][0]["name"], "walk");
}

TEST(RetargetCli, ANonHumanoidTargetIsBadInputListingTheMissingRoles) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::TempDir dir;
  const Result r =
      run({"retarget", "builtin:", "--to", data("skinned/gltf/Fox/Fox.glb"), "--out", (dir / "x.glb").string()});
  EXPECT_EQ(r.code, exit_code::kBadInput);
  EXPECT_NE(
      r.err.find("Fox.glb: expected a humanoid skeleton, found no left_upper_leg, left_lower_leg, right_upper_leg, "
                 "right_lower_leg"),
      std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.glb"));
}

TEST(RetargetCli, AMapNamingAnUnknownJointIsBadInputAtItsLineAndColumn) {
  const testing::TempDir dir;
  const std::string map = (dir / "walk.map.json").string();
  write_file_atomically(map, "{\"roles\": {\n  \"hips\": \"Pelvis\"}}");
  const Result r = run({"retarget", "builtin:", "--to", "builtin:", "--map", map, "--out", (dir / "x.bvh").string()});
  EXPECT_EQ(r.code, exit_code::kBadInput);
  EXPECT_NE(r.err.find(map + ":2:11: expected the name of a joint of the skeleton, found \"Pelvis\""),
            std::string::npos)
      << r.err;
}

TEST(RetargetCli, ASourceFrameCanBeTheReference) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::TempDir dir;
  const std::string cmu = data("bvh/cmu/01_01.bvh");
  const Result rest = run({"retarget", cmu, "--to", "builtin:", "--out", (dir / "rest.bvh").string()});
  const Result t_pose =
      run({"retarget", cmu, "--to", "builtin:", "--reference-frame", "0", "--out", (dir / "frame0.bvh").string()});
  ASSERT_EQ(rest.code, exit_code::kDone) << rest.err;
  ASSERT_EQ(t_pose.code, exit_code::kDone) << t_pose.err;
  // CMU's frame 0 is not quite its rest pose: the motion differs.
  EXPECT_NE(read_bvh((dir / "rest.bvh").string()).motion.values, read_bvh((dir / "frame0.bvh").string()).motion.values);
}

TEST(RetargetCli, TheMapInfoPrintsIsAMapFile) {
  const testing::TempDir dir;
  const Result info = run({"info", "builtin:", "--humanoid", "--json"});
  ASSERT_EQ(info.code, exit_code::kDone) << info.err;
  const std::string map = (dir / "builtin.humanoid.json").string();
  write_file_atomically(map, info.out);
  const Result r = run({"retarget", "builtin:", "--to", "builtin:", "--map", map, "--target-map", map, "--out",
                        (dir / "walk.bvh").string()});
  EXPECT_EQ(r.code, exit_code::kDone) << r.err;
  EXPECT_EQ(json::parse(r.out)["leg_ratio"], 1.0);
}

TEST(RetargetCli, HandGoalsMoveTheArmsOnly) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::TempDir dir;
  const std::string cmu = data("bvh/cmu/01_01.bvh");
  const Result plain = run({"retarget", cmu, "--to", "builtin:", "--out", (dir / "plain.bvh").string()});
  const Result goals =
      run({"retarget", cmu, "--to", "builtin:", "--hand-goals", "--out", (dir / "goals.bvh").string()});
  ASSERT_EQ(plain.code, exit_code::kDone) << plain.err;
  ASSERT_EQ(goals.code, exit_code::kDone) << goals.err;
  EXPECT_FALSE(json::parse(plain.out)["hand_goals"].get<bool>());
  EXPECT_TRUE(json::parse(goals.out)["hand_goals"].get<bool>());
  const BvhFile a = read_bvh((dir / "plain.bvh").string()), b = read_bvh((dir / "goals.bvh").string());
  ASSERT_EQ(a.motion.values.size(), b.motion.values.size());
  // Only the arms' channels change: the upper arms, forearms and the hands (which keep their world rotation).
  int arm_changed = 0;
  for (int j = 0; j < a.skeleton.joint_count(); ++j) {
    const std::string& name = a.skeleton.joint(j).name;
    const bool arm = name.find("Arm") != std::string::npos || name.find("Hand") != std::string::npos;
    const ChannelLayout& layout = a.motion.layout;
    const auto row = static_cast<std::size_t>(layout.channel_count());
    bool changed = false;
    for (std::size_t f = 0; f < static_cast<std::size_t>(a.motion.frame_count); ++f)
      for (std::size_t c = 0; c < layout.channels(j).size(); ++c) {
        const std::size_t i = f * row + static_cast<std::size_t>(layout.offset(j)) + c;
        changed |= std::abs(a.motion.values[i] - b.motion.values[i]) > 1e-6;
      }
    if (!arm) {
      EXPECT_FALSE(changed) << name;
    }
    arm_changed += changed;
  }
  EXPECT_GE(arm_changed, 4);
}

// Every command that takes --clip-file plays another skeleton's clip through the humanoid maps: the same
// motion as `retarget` writes.
TEST(ClipFile, AClipOfAnotherSkeletonIsRetargetedThroughTheMaps) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::TempDir dir;
  const std::string walk = data("bvh/bandai-locomotion/dataset-2_walk_normal_001.bvh");  // 30 fps
  const Result posed = run({"pose", "builtin:", "--clip-file", walk, "--frames", "0,45"});
  ASSERT_EQ(posed.code, exit_code::kDone) << posed.err;
  EXPECT_NE(posed.err.find("retargeted onto builtin: through the humanoid maps"), std::string::npos) << posed.err;
  const std::string baked = (dir / "walk.bvh").string();
  ASSERT_EQ(run({"retarget", walk, "--to", "builtin:", "--out", baked}).code, exit_code::kDone);
  const Result expected = run({"pose", baked, "--frames", "0,45"});
  ASSERT_EQ(expected.code, exit_code::kDone) << expected.err;
  const json got = json::parse(posed.out), want = json::parse(expected.out);
  ASSERT_EQ(got["joints"], want["joints"]);
  for (const char* frame : {"0", "45"})
    for (std::size_t j = 0; j < got["joints"].size(); ++j)
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(got["frames"][frame][j][k].get<double>(), want["frames"][frame][j][k].get<double>(), 1e-3)
            << got["joints"][j] << " at frame " << frame;
  // The hips walk: more than half a metre in 1.5 s.
  const double moved = std::hypot(got["frames"]["45"][0][0].get<double>() - got["frames"]["0"][0][0].get<double>(),
                                  got["frames"]["45"][0][2].get<double>() - got["frames"]["0"][0][2].get<double>());
  EXPECT_GT(moved, 50.0);

  // info lists the clip, convert writes it, as every command through the one loader.
  const Result info = run({"info", "builtin:", "--clip-file", walk, "--json"});
  ASSERT_EQ(info.code, exit_code::kDone) << info.err;
  ASSERT_EQ(json::parse(info.out)["clips"].size(), 1u);
  EXPECT_NEAR(json::parse(info.out)["clips"][0]["duration"].get<double>(), 272 / 30.0, 1e-3);
  const std::string glb = (dir / "walk.glb").string();
  const Result converted = run({"convert", "builtin:", glb, "--clip-file", walk});
  ASSERT_EQ(converted.code, exit_code::kDone) << converted.err;
  EXPECT_EQ(json::parse(run({"info", glb, "--json"}).out)["clips"].size(), 1u);
}

// A run's reference (its first frame) leans forward: the path stays on the ground all the same, the hips at
// their height while they run several metres (it once climbed 6 cm a frame, the run's path tilted by the lean).
TEST(ClipFile, ARunStaysOnTheGround) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const std::string run_clip = data("bvh/bandai-locomotion/dataset-2_run_normal_001.bvh");
  const Result posed = run({"pose", "builtin:", "--clip-file", run_clip, "--frames", "0,30,60"});
  ASSERT_EQ(posed.code, exit_code::kDone) << posed.err;
  const json got = json::parse(posed.out);
  const auto hips = [&](const char* frame, int axis) { return got["frames"][frame][0][axis].get<double>(); };
  EXPECT_GT(std::hypot(hips("60", 0) - hips("0", 0), hips("60", 2) - hips("0", 2)), 300.0);
  for (const char* frame : {"30", "60"}) EXPECT_NEAR(hips(frame, 1), hips("0", 1), 15.0) << frame;
}

TEST(ClipFile, OneRigStaysByNameAndANonHumanoidWithoutNamesInCommonIsRefused) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const Result same = run({"info", data("skinned/other/ozz_pab/arnaud.fbx"), "--clip-file",
                           data("skinned/other/ozz_pab/walk.fbx"), "--json"});
  ASSERT_EQ(same.code, exit_code::kDone) << same.err;
  EXPECT_EQ(same.err.find("humanoid maps"), std::string::npos) << same.err;
  const Result fox = run({"pose", "builtin:", "--clip-file", data("skinned/gltf/Fox/Fox.glb"), "--frames", "0"});
  EXPECT_EQ(fox.code, exit_code::kBadInput);
  EXPECT_NE(fox.err.find("Fox.glb: expected a humanoid skeleton, found no left_upper_leg, left_lower_leg, "
                         "right_upper_leg, right_lower_leg"),
            std::string::npos)
      << fox.err;
}

TEST(RetargetCli, UsageErrorsExitTwo) {
  const testing::TempDir dir;
  const std::string out = (dir / "x.bvh").string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"retarget", "builtin:", "--out", out},
        {"retarget", "builtin:", "--to", "builtin:", "--out", (dir / "x.txt").string()},
        {"retarget", "builtin:", "--to", "builtin:", "--reference-frame", "1000", "--out", out},
        {"retarget", "builtin:", "--to", "builtin:", "--clip", "run", "--out", out}}) {
    const Result r = run(args);
    EXPECT_EQ(r.code, exit_code::kBadUsage) << args[args.size() - 2] << ": " << r.err;
  }
}

}  // namespace
}  // namespace marionette
