// `marionette capture` as a user runs it: a photo to a clip on the built-in character (with its landmarks and an
// overlay), the landmarks file read back as keypoints, other estimators' keypoints, and bad input.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "marionette/io/errors.hpp"
#include "support/media_data.hpp"
#include "support/models.hpp"
#include "support/program.hpp"

namespace marionette {
namespace {

using json = nlohmann::ordered_json;
using testing::Result;
namespace fs = std::filesystem;

Result run(const std::vector<std::string>& args) { return testing::run_marionette(args); }

TEST(CaptureCli, APhotoBecomesAPoseWithItsLandmarksAndOverlay) {
  MARIONETTE_REQUIRE_MODELS();
  MARIONETTE_REQUIRE_MEDIA();
  testing::TempDir dir;
  const std::string photo = testing::media("messi5.jpg").string();
  const Result r = run({"capture", photo, "--model", "lite", "--out", (dir / "pose.bvh").string(), "--landmarks",
                        (dir / "landmarks.json").string(), "--overlay", (dir / "overlay_%04d.png").string()});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary["frames"], 1);
  EXPECT_EQ(summary["frames_with_person"], 1);
  EXPECT_EQ(summary["size"], json::array({548, 342}));
  EXPECT_TRUE(summary["missing"].empty());
  EXPECT_LT(summary["mean_reprojection_px"].get<double>(), 40.0);  // the fitted joints land on the person
  EXPECT_TRUE(fs::is_regular_file(dir / "pose.bvh"));
  EXPECT_TRUE(fs::is_regular_file(dir / "overlay_0000.png"));

  // The landmarks written are keypoints of ours: read back, they fit to the same pose.
  const Result again =
      run({"capture", "--keypoints", (dir / "landmarks.json").string(), "--out", (dir / "again.bvh").string()});
  ASSERT_EQ(again.code, exit_code::kDone) << again.err;
  EXPECT_EQ(json::parse(again.out)["frames_with_person"], 1);
  std::ifstream a(dir / "pose.bvh"), b(dir / "again.bvh");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}), std::string(std::istreambuf_iterator<char>(b), {}));
}

// A rig for the person: the built-in skeleton with the photo's limb lengths, another height than builtin:'s.
TEST(CaptureCli, ARigCanTakeThePersonsLengths) {
  MARIONETTE_REQUIRE_MODELS();
  MARIONETTE_REQUIRE_MEDIA();
  testing::TempDir dir;
  const std::string out = (dir / "sized.bvh").string();
  const Result r = run(
      {"capture", testing::media("messi5.jpg").string(), "--model", "lite", "--person-lengths", "100", "--out", out});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  const Result sized = run({"info", out, "--json"}), builtin = run({"info", "builtin:", "--json"});
  ASSERT_EQ(sized.code, exit_code::kDone) << sized.err;
  const double a = json::parse(sized.out)["height"].get<double>(), b = json::parse(builtin.out)["height"].get<double>();
  EXPECT_GT(std::abs(a - b), 1.0) << a << " against " << b;
  EXPECT_GT(a, 100.0);  // still a person's height in centimetres
  EXPECT_LT(a, 250.0);
}

TEST(CaptureCli, CocoKeypointsNeedTheImageSize) {
  testing::TempDir dir;
  const std::string coco = std::string(MARIONETTE_TEST_DATA_DIR) + "/keypoints/coco_results.json";
  const Result without = run({"capture", "--keypoints", coco, "--out", (dir / "a.bvh").string()});
  EXPECT_EQ(without.code, exit_code::kBadUsage) << without.err;
  EXPECT_NE(without.err.find("--size"), std::string::npos) << without.err;
  const Result with = run({"capture", "--keypoints", coco, "--size", "640x480", "--out", (dir / "a.bvh").string()});
  EXPECT_NE(with.code, exit_code::kInternalError) << with.err;  // the fixture's points are no body: fitted or refused
}

TEST(CaptureCli, BadInputIsRefusedWithAReason) {
  testing::TempDir dir;
  const std::string out = (dir / "a.bvh").string();
  {
    std::ofstream(dir / "broken.jpg") << "\xff\xd8\xff\xe0 not a jpeg";
    const Result r = run({"capture", (dir / "broken.jpg").string(), "--models", dir.path().string(), "--out", out});
    EXPECT_EQ(r.code, exit_code::kBadInput) << r.err;
    EXPECT_NE(r.err.find("fetch_models.sh"), std::string::npos) << r.err;  // the models are looked for first
  }
  MARIONETTE_REQUIRE_MODELS();
  {
    const Result r = run({"capture", (dir / "broken.jpg").string(), "--out", out});
    EXPECT_EQ(r.code, exit_code::kBadInput) << r.err;
    EXPECT_NE(r.err.find("broken.jpg"), std::string::npos) << r.err;
  }
  {
    std::ofstream(dir / "keys.json") << "{\"frames\": [1, 2";
    const Result r = run({"capture", "--keypoints", (dir / "keys.json").string(), "--out", out});
    EXPECT_EQ(r.code, exit_code::kBadInput) << r.err;
    EXPECT_NE(r.err.find("keys.json:1:"), std::string::npos) << r.err;
  }
  EXPECT_EQ(run({"capture", "x.mp4", "--model", "huge", "--out", out}).code, exit_code::kBadUsage);
  EXPECT_EQ(run({"capture", "x.mp4", "--overlay", "frame.png", "--out", out}).code, exit_code::kBadUsage);
  EXPECT_EQ(run({"capture", "x.mp4", "--out", (dir / "a.txt").string()}).code, exit_code::kBadUsage);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace marionette
