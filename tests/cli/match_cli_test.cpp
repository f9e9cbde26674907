// `marionette match build`, `match run` and `bench match`, run as child processes on a small database of
// Bandai clips (built at test time) and on the built-in walk.
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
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
std::string bvh(const std::string& relative) { return testing::shared_data("bvh/" + relative).string(); }
std::string example(const std::string& name) {
  return (std::filesystem::path(MARIONETTE_TEST_DATA_DIR) / "../../examples/match" / name).string();
}

void write_text(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }

class MatchCli : public ::testing::Test {
 protected:
  void SetUp() override {
    MARIONETTE_REQUIRE_SHARED_DATA();
    db = (dir / "small.mmdb").string();
    const Result r = run({"match", "build", bvh("bandai-locomotion/dataset-2_walk_normal_001.bvh"),
                          bvh("bandai-locomotion/dataset-2_walk-turn-left_normal_001.bvh"),
                          bvh("bandai-locomotion/dataset-2_run_normal_001.bvh"),
                          bvh("bandai-standing/dataset-1_bow_normal_001.bvh"), "--mirror", "--out", db});
    ASSERT_EQ(r.code, exit_code::kDone) << r.err;
    summary = json::parse(r.out);
  }
  testing::TempDir dir;
  std::string db;
  json summary;
};

TEST_F(MatchCli, BuildsADatabaseWithTagsAndShowsProgress) {
  EXPECT_EQ(summary["clips"], 4);
  EXPECT_EQ(summary["ranges"], 8);  // each clip and its mirror image
  EXPECT_EQ(summary["joints"], 22);
  EXPECT_GT(summary["gait_frames"]["walk"].get<int>(), 600);
  EXPECT_GT(summary["gait_frames"]["run"].get<int>(), 0);
  EXPECT_GT(summary["gait_frames"]["stand"].get<int>(), 0);
  EXPECT_TRUE(std::filesystem::exists(db));
}

TEST_F(MatchCli, RunsAScriptTheSameWayTwiceAndReportsItsQuality) {
  const std::string out = (dir / "walk.bvh").string(), again = (dir / "again.bvh").string();
  const Result r = run({"match", "run", db, "--input", example("walk_turn_stop.json"), "--out", out});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  const json report = json::parse(r.out);
  EXPECT_EQ(report["frames"], 661);  // 11 s at 60 fps, both ends
  EXPECT_GT(report["searches"].get<int>(), 100);
  EXPECT_GT(report["transitions"].get<int>(), 0);
  EXPECT_LT(report["foot_sliding_cm_s"]["locked"].get<double>(), report["foot_sliding_cm_s"]["unlocked"].get<double>());
  EXPECT_EQ(report["joint_change_deg"]["pops"], 0);
  ASSERT_EQ(run({"match", "run", db, "--input", example("walk_turn_stop.json"), "--out", again}).code,
            exit_code::kDone);
  EXPECT_EQ(read_file(out), read_file(again));  // same input, same output, bit for bit
  const BvhFile written = read_bvh(out);
  EXPECT_EQ(written.skeleton.joint_count(), 22);
  EXPECT_EQ(written.motion.frame_count, 661);
  // The brute force finds the same frames.
  const std::string brute = (dir / "brute.bvh").string();
  ASSERT_EQ(
      run({"match", "run", db, "--input", example("walk_turn_stop.json"), "--search", "brute", "--out", brute}).code,
      exit_code::kDone);
  EXPECT_EQ(read_file(out), read_file(brute));
}

TEST_F(MatchCli, RunsOnTheBuiltInCharacterAsAGlb) {
  const std::string out = (dir / "walk.glb").string();
  const Result r =
      run({"match", "run", db, "--input", example("walk_turn_stop.json"), "--character", "builtin:", "--out", out});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  const Result info = run({"info", out, "--json"});
  ASSERT_EQ(info.code, exit_code::kDone) << info.err;
  EXPECT_NE(info.out.find("\"vertices\""), std::string::npos);
}

TEST_F(MatchCli, BadInputIsRefusedWithItsPlace) {
  // A style the database does not have.
  const std::filesystem::path script = dir / "styled.json";
  write_text(script, R"({"duration": 1, "keys": [{"t": 0, "stick": [0, 1], "style": "giant"}]})");
  Result r = run({"match", "run", db, "--input", script.string(), "--out", (dir / "x.bvh").string()});
  EXPECT_EQ(r.code, exit_code::kBadInput);
  EXPECT_NE(r.err.find("keys[0].style: expected one of the database's styles (normal), found \"giant\""),
            std::string::npos)
      << r.err;
  // A BVH file given as the database, and a damaged database.
  r = run({"match", "run", bvh("bandai-locomotion/dataset-2_walk_normal_001.bvh"), "--input",
           example("walk_turn_stop.json"), "--out", (dir / "x.bvh").string()});
  EXPECT_EQ(r.code, exit_code::kBadInput);
  EXPECT_NE(r.err.find("expected a Marionette motion database (.mmdb), found a BVH file"), std::string::npos) << r.err;
  std::string bytes = read_file(db);
  bytes[bytes.size() / 2] ^= 0x20;
  write_text(dir / "damaged.mmdb", bytes);
  r = run({"match", "run", (dir / "damaged.mmdb").string(), "--input", example("walk_turn_stop.json"), "--out",
           (dir / "x.bvh").string()});
  EXPECT_EQ(r.code, exit_code::kBadInput);
  EXPECT_NE(r.err.find("damaged or truncated"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.bvh"));
  // Usage.
  EXPECT_EQ(run({"match", "run", db, "--input", example("walk_turn_stop.json"), "--out", "x.txt"}).code,
            exit_code::kBadUsage);
  EXPECT_EQ(run({"match", "build", bvh("bandai-locomotion/dataset-2_walk_normal_001.bvh"), "--out", "x.bvh"}).code,
            exit_code::kBadUsage);
  // A skeleton that is not humanoid enough.
  r = run(
      {"match", "build", testing::test_data("bvh_valid/multi_root.bvh").string(), "--out", (dir / "y.mmdb").string()});
  EXPECT_EQ(r.code, exit_code::kBadInput) << r.err;
}

TEST_F(MatchCli, WeightsChangeWhatIsMatchedAndBadOnesAreUsageErrors) {
  const std::string plain = (dir / "plain.bvh").string(), weighted = (dir / "weighted.bvh").string();
  Result r = run({"match", "run", db, "--input", example("walk_turn_stop.json"), "--out", plain});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  EXPECT_EQ(json::parse(r.out)["weights"],
            "foot_position=0.75,foot_velocity=1,hips_velocity=1,trajectory_position=1,trajectory_direction=1.5");
  r = run({"match", "run", db, "--input", example("walk_turn_stop.json"), "--weights",
           "foot_velocity=0, trajectory_position=3", "--out", weighted});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  EXPECT_EQ(json::parse(r.out)["weights"],
            "foot_position=0.75,foot_velocity=0,hips_velocity=1,trajectory_position=3,trajectory_direction=1.5");
  EXPECT_NE(read_file(plain), read_file(weighted));  // other weights, other frames matched
  for (const auto& [weights, message] : std::vector<std::pair<std::string, std::string>>{
           {"feet=1",
            "--weights: expected GROUP=VALUE with GROUP one of foot_position, foot_velocity, "
            "hips_velocity, trajectory_position, trajectory_direction, found \"feet=1\""},
           {"hips_velocity=-1", "--weights: hips_velocity: expected a weight from 0 to 100, found \"-1\""},
           {"hips_velocity=2x", "found \"2x\""},
           {"hips_velocity=1,hips_velocity=2", "expected each group once, found hips_velocity twice"}}) {
    r = run({"match", "run", db, "--input", example("walk_turn_stop.json"), "--weights", weights, "--out", plain});
    EXPECT_EQ(r.code, exit_code::kBadUsage) << weights;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    r = run({"bench", "match", db, "--weights", weights});
    EXPECT_EQ(r.code, exit_code::kBadUsage) << weights;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
}

TEST_F(MatchCli, BenchTimesBothSearchesAndTheUpdate) {
  const Result r = run({"bench", "match", db, "--weights", "trajectory_direction=2"});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["weights"],
            "foot_position=0.75,foot_velocity=1,hips_velocity=1,trajectory_position=1,trajectory_direction=2");
  EXPECT_GT(out["boxes_us"]["median"].get<double>(), 0.0);
  EXPECT_GT(out["brute_us"]["median"].get<double>(), 0.0);
  EXPECT_GT(out["update_us"]["median"].get<double>(), 0.0);
  EXPECT_TRUE(out.contains("simd_target"));
}

}  // namespace
}  // namespace marionette
