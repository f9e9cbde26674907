// `marionette ik`, run as a child process (MARIONETTE_BIN, set by CTest): the pose it writes reaches the
// targets and keeps the other channels, and bad input gives exit 2 (usage) or 1 (file).
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "marionette/bvh/bvh.hpp"
#include "marionette/character/character.hpp"
#include "marionette/io/file.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "support/program.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using testing::Result;
using testing::TempDir;
Result run(const std::vector<std::string>& args) { return testing::run_marionette(args); }

std::vector<Transform> model_of(const BvhFile& bvh, int frame) {
  Pose pose(bvh.skeleton.joint_count());
  pose_from_channels(bvh.skeleton, bvh.motion.layout, bvh.motion.frame(frame), pose);
  std::vector<Transform> model(static_cast<std::size_t>(bvh.skeleton.joint_count()));
  LocalToModelJob{&bvh.skeleton, &pose, Transform::Identity(), model}.run();
  return model;
}

std::string target_arg(const std::string& joint, const Eigen::Vector3d& p) {
  return fmt::format("{}={},{},{}", joint, p.x(), p.y(), p.z());
}

// Solves on a copy of the file written as BVH, and checks the pose written: targets reached, pins held,
// channels of joints the solve does not move exactly as in the source frame.
void expect_solve_reaches(const std::string& spec, const std::string& hand, const std::string& pin, int frame) {
  SCOPED_TRACE(spec);
  const TempDir dir;
  // The source as BVH, so the source frame can be read back channel by channel.
  const std::string source = (dir / "source.bvh").string();
  ASSERT_EQ(run({"convert", spec, source}).code, 0);
  const BvhFile before = read_bvh(source);
  const Skeleton& s = before.skeleton;
  const std::vector<Transform> start = model_of(before, frame);
  const int h = *s.find(hand), p = *s.find(pin);
  const Eigen::AlignedBox3d box = [&] {
    Eigen::AlignedBox3d b;
    for (const Transform& t : start) b.extend(t.translation());
    return b;
  }();
  const double height = box.sizes().maxCoeff();
  // A short way from where the hand is, towards the body: reachable.
  const Eigen::Vector3d target =
      start[static_cast<std::size_t>(h)].translation() + Eigen::Vector3d(0.05, 0.08, 0.06) * height;
  const std::string out = (dir / "pose.bvh").string();
  const Result r = run({"ik", source, "--frame", std::to_string(frame), "--target", target_arg(hand, target), "--pin",
                        pin, "--chain", "6", "--max-iterations", "200", "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j.at("converged").get<bool>());
  ASSERT_EQ(j.at("effectors").size(), 2u);
  EXPECT_EQ(j.at("effectors")[0].at("joint"), hand);
  EXPECT_EQ(j.at("effectors")[1].at("pinned"), true);
  EXPECT_GT(j.at("iterations").get<int>(), 0);
  for (const json& e : j.at("effectors")) EXPECT_LE(e.at("residual").get<double>(), 1e-4 * height);

  const BvhFile after = read_bvh(out);
  ASSERT_EQ(after.motion.frame_count, 1);
  ASSERT_EQ(after.motion.layout, before.motion.layout);
  const std::vector<Transform> solved = model_of(after, 0);
  EXPECT_LE((solved[static_cast<std::size_t>(h)].translation() - target).norm(), 1e-4 * height);
  EXPECT_LE(
      (solved[static_cast<std::size_t>(p)].translation() - start[static_cast<std::size_t>(p)].translation()).norm(),
      1e-4 * height);
  // Only the ancestors of the hand (6) and of the pin (6) may change.
  std::vector<bool> may_move(static_cast<std::size_t>(s.joint_count()), false);
  for (int effector : {h, p}) {
    int a = s.joint(effector).parent;
    for (int count = 0; a >= 0 && count < 6; ++count, a = s.joint(a).parent)
      may_move[static_cast<std::size_t>(a)] = true;
  }
  const std::span<const double> a = before.motion.frame(frame), b = after.motion.frame(0);
  for (int joint = 0; joint < s.joint_count(); ++joint) {
    if (may_move[static_cast<std::size_t>(joint)]) continue;
    for (std::size_t c = 0; c < before.motion.layout.channels(joint).size(); ++c) {
      const auto i = static_cast<std::size_t>(before.motion.layout.offset(joint)) + c;
      EXPECT_EQ(a[i], b[i]) << s.joint(joint).name << " channel " << c;
    }
  }
}

TEST(IkCli, SolvesTheBuiltinCharacter) { expect_solve_reaches("builtin:", "LeftHand", "RightHand", 12); }

TEST(IkCli, SolvesSharedBvhFiles) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  expect_solve_reaches(testing::shared_data("bvh/cmu/01_01.bvh").string(), "LeftHand", "LeftFoot", 40);
  expect_solve_reaches(testing::shared_data("bvh/lafan1/Geno_bind.bvh").string(), "RightHand", "LeftHand", 0);
}

TEST(IkCli, UnreachableTargetEndsFinite) {
  const TempDir dir;
  const Result r =
      run({"ik", "builtin:", "--target", "LeftHand=1000,100,0", "--chain", "3", "--out", (dir / "far.bvh").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_FALSE(j.at("converged").get<bool>());
  const double residual = j.at("effectors")[0].at("residual").get<double>();
  EXPECT_TRUE(std::isfinite(residual));
  EXPECT_LT(residual, 1000.0);
  EXPECT_NO_THROW(read_bvh(dir / "far.bvh"));
}

TEST(IkCli, BadInputExitCodes) {
  const TempDir dir;
  const std::string out = (dir / "x.bvh").string();
  const auto expect = [&](const std::vector<std::string>& args, int code, const std::string& message) {
    const Result r = run(args);
    EXPECT_EQ(r.code, code) << fmt::format("{}", fmt::join(args, " ")) << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  };
  expect({"ik", "builtin:", "--target", "Nobody=1,2,3", "--out", out}, 2, "no joint named \"Nobody\"");
  expect({"ik", "builtin:", "--target", "LeftHand=1,2", "--out", out}, 2, "expected JOINT=x,y,z");
  expect({"ik", "builtin:", "--target", "LeftHand=1,2,x", "--out", out}, 2, "expected JOINT=x,y,z");
  expect({"ik", "builtin:", "--target", "LeftHand=1,2,3,4", "--out", out}, 2, "expected JOINT=x,y,z");
  expect({"ik", "builtin:", "--target", "LeftHand=nan,2,3", "--out", out}, 2, "expected JOINT=x,y,z");
  expect({"ik", "builtin:", "--target", "1,2,3", "--out", out}, 2, "expected JOINT=x,y,z");
  expect({"ik", "builtin:", "--target", "LeftHand=1,2,3", "--pin", "Nobody", "--out", out}, 2, "--pin");
  expect({"ik", "builtin:", "--target", "LeftHand=1,2,3", "--frame", "1000", "--out", out}, 2, "--frame");
  expect({"ik", "builtin:", "--target", "LeftHand=1,2,3"}, 2, "--out");
  expect({"ik", "builtin:", "--out", out}, 2, "--target");
  expect({"ik", (dir / "missing.bvh").string(), "--target", "LeftHand=1,2,3", "--out", out}, 1, "missing.bvh");
  const std::string limits = (dir / "bad.limits.json").string();
  write_file_atomically(limits, R"({"joints": {"LeftArm": {"axes": [1, 2]}}})");
  expect({"ik", "builtin:", "--target", "LeftHand=1,2,3", "--limits", limits, "--out", out}, 1, "bad.limits.json");
  // Both ways of choosing limits at once is a usage error, not a silent choice of one.
  expect({"ik", "builtin:", "--target", "LeftHand=1,2,3", "--limits", limits, "--no-limits", "--out", out}, 2,
         "excludes");
  expect({"ik", "builtin:", "--target", "LeftHand=1,2,3", "--out", (dir / "pose.txt").string()}, 2,
         "--out: expected a file ending in .bvh, found");
}

}  // namespace
}  // namespace marionette
