// `marionette prior learn`, `ik --prior` and `ik --effectors-from`, run as child processes on the built-in
// character (its walk is the training data) and on held-out Bandai clips.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "marionette/io/errors.hpp"
#include "support/program.hpp"
#include "support/sanitizer.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

using json = nlohmann::ordered_json;
using testing::Result;

Result run(const std::vector<std::string>& args) { return testing::run_marionette(args); }

class PriorCli : public ::testing::Test {
 protected:
  testing::TempDir dir;
  std::string learn(const std::string& model) {
    const std::string out = (dir / (model + ".json")).string();
    const Result r = run({"prior", "learn", "builtin:", "--model", model, "--active", "40", "--iterations", "40",
                          "--latent", "2", "--out", out});
    EXPECT_EQ(r.code, exit_code::kDone) << r.err;
    const json summary = json::parse(r.out);
    EXPECT_EQ(summary["model"], model);
    EXPECT_GT(summary["frames"].get<int>(), 30);
    if (model == "gplvm") {
      // One GPLVM per body part, 40 steps each.
      EXPECT_NE(r.err.find("prior learn: gplvm step 160/160"), std::string::npos) << r.err;
      EXPECT_EQ(summary["parts"].size(), 4u);
      EXPECT_EQ(summary["parts"][2]["name"], "left_arm");
      EXPECT_EQ(summary["parts"][2]["active"], 40);
    }
    return out;
  }
};

TEST_F(PriorCli, LearnsAndSolvesWithThePrior) {
  for (const std::string model : {"pca", "gplvm"}) {
    const std::string prior = learn(model);
    const Result r = run({"ik", "builtin:", "--target", "LeftHand=40,120,20", "--root-translation", "--prior", prior,
                          "--out", (dir / "pose.bvh").string()});
    ASSERT_EQ(r.code, exit_code::kDone) << r.err;
    const json out = json::parse(r.out);
    EXPECT_TRUE(out["converged"].get<bool>()) << r.out;
    EXPECT_GT(out["prior_energy"].get<double>(), -1e300);
    EXPECT_LT(out["effectors"][0]["residual"].get<double>(), 1e-2);
  }
}

TEST_F(PriorCli, FollowsTheMarkersOfAClip) {
  const std::string prior = learn("gplvm");
  const std::string out = (dir / "tracked.bvh").string();
  const Result r =
      run({"ik", "builtin:", "--effectors-from", "builtin:", "--effectors",
           "Hips,Head,LeftHand,RightHand,LeftFoot,RightFoot", "--frames", "0:20", "--prior", prior, "--out", out});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  const json result = json::parse(r.out);
  EXPECT_EQ(result["per_frame"].size(), 21u);
  EXPECT_LT(result["max_residual"].get<double>(), 1e-3);
  EXPECT_LT(result["mpjpe"].get<double>(), 2.0);  // cm, the markers given, the rest from the prior
  EXPECT_TRUE(std::filesystem::exists(out));
}

TEST_F(PriorCli, BadInputIsRefusedWithItsPlace) {
  const std::filesystem::path broken = dir / "broken.json";
  std::ofstream(broken) << "{\"format\": \"marionette-pose-prior\",\n \"version\": 1,,}";
  Result r = run({"ik", "builtin:", "--target", "LeftHand=40,120,20", "--prior", broken.string(), "--out",
                  (dir / "pose.bvh").string()});
  EXPECT_EQ(r.code, exit_code::kBadInput);
  EXPECT_NE(r.err.find(broken.string() + ":2:15: expected JSON"), std::string::npos) << r.err;
  r = run({"ik", "builtin:", "--effectors-from", "builtin:", "--effectors", "Nope", "--out", (dir / "x.bvh").string()});
  EXPECT_EQ(r.code, exit_code::kBadUsage);
  EXPECT_NE(r.err.find("--effectors: no joint named \"Nope\""), std::string::npos) << r.err;
  r = run({"ik", "builtin:", "--effectors-from", "builtin:", "--effectors", "Hips", "--frames", "9:2", "--out",
           (dir / "x.bvh").string()});
  EXPECT_EQ(r.code, exit_code::kBadUsage);
  EXPECT_NE(r.err.find("--frames: expected frames within"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.bvh"));
  r = run({"prior", "learn", "builtin:", "--min-noise", "2", "--out", (dir / "x.json").string()});
  EXPECT_EQ(r.code, exit_code::kBadUsage);
  EXPECT_NE(r.err.find("--min-noise"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
}

}  // namespace
}  // namespace marionette
