// `marionette render` and `marionette bench render` as a user runs them: the images they write, their JSON,
// their exit codes.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "render_test_support.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using testing::changed_fraction;
using testing::covered_fraction;
using testing::read_png;
using testing::TempDir;

testing::Result render(const std::vector<std::string>& args) {
  std::vector<std::string> all = {testing::marionette_bin(), "render"};
  all.insert(all.end(), args.begin(), args.end());
  return testing::run(all);
}

// Renders and reads back one image, failing the test with the program's message otherwise.
Image render_image(const TempDir& dir, const std::string& name, std::vector<std::string> args) {
  const fs::path out = dir / (name + ".png");
  args.insert(args.end(), {"--size", "320x240", "--out", out.string()});
  const testing::Result r = render(args);
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? read_png(out) : Image{};
}

TEST(RenderCommand, WritesTheImageAndSaysWhere) {
  MARIONETTE_REQUIRE_GL();
  TempDir dir;
  const testing::Result r =
      render({"builtin:", "--time", "0.3", "--size", "200x150", "--out", (dir / "a.png").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["files"], nlohmann::json::array({(dir / "a.png").string()}));
  EXPECT_EQ(summary["size"], nlohmann::json::array({200, 150}));
  const Image image = read_png(dir / "a.png");
  EXPECT_EQ(image.width, 200);
  EXPECT_EQ(image.height, 150);
  EXPECT_GT(covered_fraction(image), 0.05);
  // Atomically written: nothing else is left in the folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(RenderCommand, TheSkeletonViewDiffersFromTheSkinViews) {
  MARIONETTE_REQUIRE_GL();
  TempDir dir;
  const Image skeleton = render_image(dir, "skeleton", {"builtin:", "--view", "skeleton"});
  const Image skin = render_image(dir, "skin", {"builtin:", "--view", "skin"});
  const Image weights = render_image(dir, "weights", {"builtin:", "--view", "weights"});
  EXPECT_GT(changed_fraction(skeleton, skin), 0.05);
  EXPECT_GT(changed_fraction(skin, weights), 0.05);
}

TEST(RenderCommand, CpuAndGpuSkinningRenderAlike) {
  MARIONETTE_REQUIRE_GL();
  TempDir dir;
  for (const char* method : {"lbs", "dqs"}) {
    const std::vector<std::string> common = {"builtin:", "--frame", "17", "--method", method};
    std::vector<std::string> cpu = common, gpu = common;
    cpu.insert(cpu.end(), {"--skinning", "cpu"});
    gpu.insert(gpu.end(), {"--skinning", "gpu"});
    EXPECT_LT(changed_fraction(render_image(dir, "cpu", cpu), render_image(dir, "gpu", gpu)), 0.002) << method;
  }
}

TEST(RenderCommand, YawAndPitchTurnTheCamera) {
  MARIONETTE_REQUIRE_GL();
  TempDir dir;
  const Image front = render_image(dir, "front", {"builtin:"});
  const Image full_turn = render_image(dir, "full_turn", {"builtin:", "--yaw", "360"});
  const Image side = render_image(dir, "side", {"builtin:", "--yaw", "90"});
  const Image above = render_image(dir, "above", {"builtin:", "--pitch", "40"});
  EXPECT_LT(changed_fraction(front, full_turn), 0.002);
  EXPECT_GT(changed_fraction(front, side), 0.05);
  EXPECT_GT(changed_fraction(front, above), 0.05);
  EXPECT_EQ(render({"builtin:", "--pitch", "90", "--out", (dir / "x.png").string()}).code, 2);
}

TEST(RenderCommand, FramesWriteANumberedSequence) {
  MARIONETTE_REQUIRE_GL();
  TempDir dir;
  const testing::Result r =
      render({"builtin:", "--frames", "2:11:3", "--size", "160x120", "--out", (dir / "walk_%04d.png").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"walk_0002.png", "walk_0005.png", "walk_0008.png", "walk_0011.png"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 4);
  EXPECT_GT(changed_fraction(read_png(dir / "walk_0002.png"), read_png(dir / "walk_0011.png")), 0.005);
}

TEST(RenderCommand, TurntableGoesAroundTheCharacter) {
  MARIONETTE_REQUIRE_GL();
  TempDir dir;
  const testing::Result r =
      render({"builtin:", "--turntable", "4", "--size", "160x120", "--out", (dir / "turn%d.png").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const Image front = read_png(dir / "turn0.png"), side = read_png(dir / "turn1.png");
  EXPECT_TRUE(fs::exists(dir / "turn3.png"));
  EXPECT_GT(changed_fraction(front, side), 0.01);
}

TEST(RenderCommand, BadUsageExitsWithTwoAndBadInputWithOne) {
  TempDir dir;
  const std::string out = (dir / "x.png").string();
  EXPECT_EQ(render({"builtin:", "--frames", "0:3", "--out", out}).code, 2);        // no %d for the numbers
  EXPECT_EQ(render({"builtin:", "--out", (dir / "x%04d.png").string()}).code, 2);  // a %d but one image
  EXPECT_EQ(render({"builtin:", "--frames", "5:1", "--out", (dir / "x%d.png").string()}).code, 2);
  EXPECT_EQ(render({"builtin:", "--size", "12x", "--out", out}).code, 2);
  EXPECT_EQ(render({"builtin:", "--time", "1", "--frame", "2", "--out", out}).code, 2);
  EXPECT_EQ(render({"builtin:", "--view", "weights", "--skinning", "tpu", "--out", out}).code, 2);
  const testing::Result missing = render({(dir / "missing.bvh").string(), "--out", out});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("missing.bvh"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCommand, SkeletonOnlyFilesRenderTheirSkeleton) {
  MARIONETTE_REQUIRE_GL();
  TempDir dir;
  const fs::path bvh = dir / "walk.bvh";
  ASSERT_EQ(testing::run({testing::marionette_bin(), "convert", "builtin:", bvh.string()}).code, 0);
  EXPECT_GT(covered_fraction(render_image(dir, "bvh", {bvh.string()})), 0.01);
  EXPECT_EQ(render({bvh.string(), "--view", "skin", "--out", (dir / "skin.png").string()}).code, 2);
}

TEST(BenchRender, ComparesCpuAndGpuSkinningPerFrame) {
  MARIONETTE_REQUIRE_GL();
  const testing::Result r = testing::run(
      {testing::marionette_bin(), "bench", "render", "--vertices", "20000", "--seconds", "0.2", "--size", "160x120"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["vertices"].get<int>(), 10000);
  for (const char* view : {"CPU LBS", "GPU LBS", "CPU DQS", "GPU DQS"}) EXPECT_GT(j[view]["fps"].get<double>(), 0.0);
  EXPECT_GT(j["CPU LBS"]["cpu_skinning_ms"].get<double>(), 0.0);
  EXPECT_EQ(j["GPU LBS"]["cpu_skinning_ms"].get<double>(), 0.0);
}

}  // namespace
}  // namespace marionette
