// `marionette bake`, run as a child process: what it writes reads back (BVH through our reader, .glb through
// the glTF reader) to the poses the keys give at every sample, and bad projects exit with 1.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/animation/pose_keys_animation.hpp"
#include "marionette/animation/track_animation.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/gltf/gltf_reader.hpp"
#include "marionette/io/file.hpp"
#include "marionette/project/project.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "render_test_support.hpp"

namespace marionette {
namespace {

using testing::Result;
using testing::run;
using testing::TempDir;

const std::string kExample = testing::test_data("../../examples/builtin_wave.json").string();

std::vector<Eigen::Vector3d> world_positions(const Skeleton& s, const Pose& pose) {
  std::vector<Transform> model(static_cast<std::size_t>(s.joint_count()));
  EXPECT_TRUE((LocalToModelJob{&s, &pose, Transform::Identity(), model}.run()));
  std::vector<Eigen::Vector3d> out;
  for (const Transform& t : model) out.push_back(t.translation());
  return out;
}

std::vector<Eigen::Vector3d> keyed_positions(const Project& p, double time) {
  const PoseKeysAnimation animation = PoseKeysBuilder{}(p.character.skeleton, p.clip);
  Pose pose(p.character.skeleton.joint_count());
  EXPECT_TRUE((PoseKeysSamplingJob{&animation, time, &pose}.run()));
  return world_positions(p.character.skeleton, pose);
}

// Largest distance between corresponding joints.
double largest_gap(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  EXPECT_EQ(a.size(), b.size());
  double gap = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) gap = std::max(gap, (a[i] - b[i]).norm());
  return gap;
}

constexpr double kHeight = 175.0;  // the built-in character, in centimetres

TEST(Bake, BvhReadsBackToTheSampledPoses) {
  TempDir dir;
  const Result r = run({testing::marionette_bin(), "bake", kExample, "--out", (dir / "wave.bvh").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"frames\":211"), std::string::npos) << r.out;
  const Project p = read_project(kExample);
  const BvhFile bvh = read_bvh(dir / "wave.bvh");
  ASSERT_EQ(bvh.skeleton.joint_count(), p.character.skeleton.joint_count());
  ASSERT_TRUE(p.character.channel_layout.has_value());
  EXPECT_EQ(bvh.motion.layout, *p.character.channel_layout);  // every joint keeps its channel order
  EXPECT_DOUBLE_EQ(bvh.motion.frame_time, 1.0 / 30.0);
  ASSERT_EQ(bvh.motion.frame_count, 211);
  Pose pose(bvh.skeleton.joint_count());
  for (int f = 0; f < bvh.motion.frame_count; ++f) {
    pose_from_channels(bvh.skeleton, bvh.motion.layout, bvh.motion.frame(f), pose);
    EXPECT_LT(largest_gap(world_positions(bvh.skeleton, pose), keyed_positions(p, f / 30.0)), 1e-6 * kHeight) << f;
  }
}

TEST(Bake, FpsSetsTheSampling) {
  TempDir dir;
  const Result r = run({testing::marionette_bin(), "bake", kExample, "--fps", "10", "--out", (dir / "w.bvh").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const BvhFile bvh = read_bvh(dir / "w.bvh");
  EXPECT_EQ(bvh.motion.frame_count, 71);
  EXPECT_DOUBLE_EQ(bvh.motion.frame_time, 0.1);
}

TEST(Bake, GlbReadsBackToTheSampledPoses) {
  for (const std::string interpolation : {"cubicspline", "linear"}) {
    TempDir dir;
    const Result r = run({testing::marionette_bin(), "bake", kExample, "--out", (dir / "wave.glb").string(),
                          "--interpolation", interpolation});
    ASSERT_EQ(r.code, 0) << r.err;
    const Project p = read_project(kExample);
    const GltfFile gltf = read_gltf(dir / "wave.glb");
    ASSERT_EQ(gltf.skeleton.joint_count(), p.character.skeleton.joint_count());
    EXPECT_EQ(gltf.meshes.size(), p.character.meshes.size());  // the skin goes with it
    ASSERT_EQ(gltf.clips.size(), 1u);
    const RawTrackClip& clip = gltf.clips[0];
    EXPECT_NEAR(clip.duration, 7.0, 1e-6);
    EXPECT_EQ(clip.joints[0].rotation.interpolation,
              interpolation == "linear" ? TrackInterpolation::Linear : TrackInterpolation::CubicSpline);
    const TrackAnimation animation = TrackAnimationBuilder{}(gltf.skeleton, clip);
    Pose pose(gltf.skeleton.joint_count());
    for (int f = 0; f <= 210; ++f) {
      TrackSamplingJob{&animation, f / 30.0, WrapMode::Clamp, &pose}.run();
      // Stored as float.
      EXPECT_LT(largest_gap(world_positions(gltf.skeleton, pose), keyed_positions(p, f / 30.0)), 1e-5 * kHeight)
          << interpolation << " " << f;
    }
    // Between the samples the cubic form follows the keys' curve closely.
    if (interpolation == "cubicspline")
      for (double t = 0.01; t < 7.0; t += 0.37) {
        TrackSamplingJob{&animation, t, WrapMode::Clamp, &pose}.run();
        EXPECT_LT(largest_gap(world_positions(gltf.skeleton, pose), keyed_positions(p, t)), 1e-3 * kHeight) << t;
      }
  }
}

TEST(Bake, BadProjectsExitWithOneAndSayWhy) {
  TempDir dir;
  write_file_atomically(dir / "broken.json", "{\n  \"format\": \"marionette-keys\",\n  \"version\": 1\n  \"x\": 2}");
  Result r =
      run({testing::marionette_bin(), "bake", (dir / "broken.json").string(), "--out", (dir / "o.bvh").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find((dir / "broken.json").string() + ":4:3: expected JSON, found the string \"x\""),
            std::string::npos)
      << r.err;
  write_file_atomically(dir / "newer.json", R"({"format": "marionette-keys", "version": 2, "keys": []})");
  r = run({testing::marionette_bin(), "bake", (dir / "newer.json").string(), "--out", (dir / "o.glb").string()});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("made by a newer Marionette (version 2), this one reads version 1"), std::string::npos) << r.err;
  r = run({testing::marionette_bin(), "bake", (dir / "missing.json").string(), "--out", (dir / "o.bvh").string()});
  EXPECT_EQ(r.code, 1) << r.err;
  r = run({testing::marionette_bin(), "bake", kExample, "--out", (dir / "o.fbx").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  r = run({testing::marionette_bin(), "bake", kExample, "--fps", "0", "--out", (dir / "o.bvh").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  // A day of keys at 30 fps would be millions of samples: refused, not baked into gigabytes.
  write_file_atomically(dir / "long.json", R"({"format": "marionette-keys", "version": 1, "character": "builtin:",
      "length": 86400, "keys": [{"time": 0}, {"time": 86400}]})");
  r = run({testing::marionette_bin(), "bake", (dir / "long.json").string(), "--out", (dir / "o.bvh").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("give a lower --fps"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "o.bvh"));
  // Other commands open it at a rate that keeps it small.
  r = run({testing::marionette_bin(), "info", (dir / "long.json").string()});
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(Bake, OtherCommandsOpenAProject) {
  const Result r = run({testing::marionette_bin(), "info", kExample});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"wave\": keyframed, 7 s"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace marionette
