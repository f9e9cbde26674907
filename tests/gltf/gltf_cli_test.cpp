// `marionette skin`, `convert OUT.glb` and `info` on glTF files, run as a child process (MARIONETTE_BIN, which
// CTest sets): outputs against the library, exit codes for bad usage and bad input.
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "marionette/character/character.hpp"
#include "marionette/gltf/gltf_reader.hpp"
#include "marionette/io/file.hpp"
#include "marionette/playback/animated_character.hpp"
#include "marionette/skinning/reference_skinning.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out, err;
};

class GltfCli : public ::testing::Test {
 protected:
  void SetUp() override {
    MARIONETTE_REQUIRE_SHARED_DATA();
    const char* bin = std::getenv("MARIONETTE_BIN");
    if (bin == nullptr) GTEST_SKIP() << "MARIONETTE_BIN is not set (ctest sets it to the marionette program)";
    bin_ = bin;
    dir_ = fs::temp_directory_path() /
           fmt::format("marionette-gltf-cli-{}", ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  static std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  }

  Result run(const std::vector<std::string>& args) const {
    std::string command = quoted(bin_);
    for (const std::string& a : args) command += " " + quoted(a);
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const int status = std::system((command + " >" + quoted(out) + " 2>" + quoted(err)).c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out), read_file(err)};
  }

  fs::path path(const std::string& name) const { return dir_ / name; }

 private:
  std::string bin_;
  fs::path dir_;
};

std::string data(const std::string& relative) { return testing::shared_data(relative).string(); }

// Every mesh's vertices posed by clip `clip` at `time`, skinned in double precision: what the .f32 file must
// hold.
std::vector<Eigen::Vector3d> expected_positions(Character c, int clip, double time, SkinningMethod method) {
  AnimatedCharacter posed(std::move(c));
  posed.update({clip, time, WrapMode::Clamp});
  std::vector<Eigen::Vector3d> all;
  for (std::size_t m = 0; m < posed.meshes().size(); ++m) {
    const SkinnedMesh& mesh = posed.meshes()[m];
    std::vector<Eigen::Vector3d> positions(mesh.vertex_count()), normals(mesh.vertex_count());
    reference_skinning(method, mesh, posed.skinning_matrices(m), positions, normals);
    all.insert(all.end(), positions.begin(), positions.end());
  }
  return all;
}

void expect_f32_positions(const std::string& bytes, const std::vector<Eigen::Vector3d>& expected, double tolerance) {
  ASSERT_EQ(bytes.size(), expected.size() * 3 * sizeof(float));
  double worst = 0.0;
  for (std::size_t v = 0; v < expected.size(); ++v) {
    float p[3];
    std::memcpy(p, bytes.data() + v * sizeof p, sizeof p);
    worst = std::max(worst, (Eigen::Vector3d(p[0], p[1], p[2]) - expected[v]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, tolerance);
}

TEST_F(GltfCli, SkinWritesEveryPrimitivesWorldPositionsAsFloat32) {
  const std::string robot = data("skinned/gltf/Robot/robot.glb");
  const Result r = run({"skin", robot, "--clip", "Robot_Dance", "--time", "1.0", "--out", path("robot.f32")});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["clip"], "Robot_Dance");
  EXPECT_EQ(summary["primitives"].size(), 19u);
  EXPECT_EQ(summary["vertices"], 7218);
  const Character c = load_character(robot);
  expect_f32_positions(read_file(path("robot.f32")), expected_positions(c, 0, 1.0, SkinningMethod::Linear), 1e-5);
}

TEST_F(GltfCli, SkinReadsFrameNOfAKeyframeClipAsTimeNOver30) {
  const std::string fox = data("skinned/gltf/Fox/Fox.glb");
  const Result r = run({"skin", fox, "--clip", "2", "--frame", "9", "--method", "dqs", "--out", path("fox.f32")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["time"].get<double>(), 0.3);
  const Character c = load_character(fox);
  expect_f32_positions(read_file(path("fox.f32")), expected_positions(c, 2, 0.3, SkinningMethod::DualQuaternion), 1e-4);
}

TEST_F(GltfCli, SkinKeepsTheRestPoseWithoutClips) {
  const std::string quad = data("skinned/gltf/QuadSkin/quad_skin.glb");
  const Result r = run({"skin", quad, "--time", "0", "--out", path("quad.f32")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["clip"].is_null());
  EXPECT_NE(r.err.find("more than 8 influences"), std::string::npos);
  expect_f32_positions(read_file(path("quad.f32")),
                       expected_positions(load_character(quad), -1, 0.0, SkinningMethod::Linear), 1e-5);
}

TEST_F(GltfCli, SkinWritesObjAndPly) {
  const std::string simple = data("skinned/gltf/SimpleSkin/simple_skin.gltf");
  ASSERT_EQ(run({"skin", simple, "--time", "1", "--out", path("simple.obj")}).code, 0);
  const std::string obj = read_file(path("simple.obj"));
  std::size_t v = 0, f = 0;
  for (std::size_t at = 0; at < obj.size(); at = obj.find('\n', at) + 1) {
    v += obj.compare(at, 2, "v ") == 0;
    f += obj.compare(at, 2, "f ") == 0;
  }
  EXPECT_EQ(v, 10u);
  EXPECT_EQ(f, 8u);
  EXPECT_NE(obj.find("v -1 1.5 0\n"), std::string::npos);  // vertex 9 at 1 s (see the known-answer test)
  ASSERT_EQ(run({"skin", simple, "--time", "1", "--out", path("simple.ply")}).code, 0);
  const std::string ply = read_file(path("simple.ply"));
  EXPECT_EQ(ply.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_NE(ply.find("element vertex 10\n"), std::string::npos);
  EXPECT_NE(ply.find("element face 8\n"), std::string::npos);
  const std::size_t header = ply.find("end_header\n") + 11;
  EXPECT_EQ(ply.size(), header + 10 * 6 * sizeof(float) + 8 * (1 + 3 * sizeof(std::uint32_t)));
}

TEST_F(GltfCli, SkinRejectsBadUsageAndBadInput) {
  const std::string fox = data("skinned/gltf/Fox/Fox.glb");
  EXPECT_EQ(run({"skin", fox, "--time", "0", "--out", path("fox.stl")}).code, 2);
  EXPECT_EQ(run({"skin", fox, "--time", "0", "--frame", "1", "--out", path("fox.obj")}).code, 2);
  EXPECT_EQ(run({"skin", fox, "--out", path("fox.obj")}).code, 2);
  const Result unknown_clip = run({"skin", fox, "--clip", "Swim", "--time", "0", "--out", path("fox.obj")});
  EXPECT_EQ(unknown_clip.code, 2);
  EXPECT_NE(unknown_clip.err.find("\"Survey\", \"Walk\", \"Run\""), std::string::npos) << unknown_clip.err;
  EXPECT_EQ(run({"skin", fox, "--time", "-1", "--out", path("fox.obj")}).code, 2);
  const Result malformed = run(
      {"skin", testing::test_data("gltf_malformed/nan_position.gltf").string(), "--time", "0", "--out", path("x.obj")});
  EXPECT_EQ(malformed.code, 1);
  EXPECT_NE(malformed.err.find("expected finite numbers"), std::string::npos) << malformed.err;
  EXPECT_FALSE(fs::exists(path("fox.obj")));
  EXPECT_FALSE(fs::exists(path("x.obj")));
}

TEST_F(GltfCli, ConvertWritesGlbThatReadsBack) {
  ASSERT_EQ(run({"convert", data("skinned/gltf/Robot/robot.glb"), path("robot.glb")}).code, 0);
  const GltfFile robot = read_gltf(path("robot.glb"));
  EXPECT_EQ(robot.skeleton.joint_count(), 44);
  EXPECT_EQ(robot.meshes.size(), 19u);
  EXPECT_EQ(robot.clips.size(), 14u);
  ASSERT_EQ(run({"convert", data("bvh/cmu/01_01.bvh"), path("walk.glb")}).code, 0);
  const GltfFile walk = read_gltf(path("walk.glb"));
  EXPECT_EQ(walk.skeleton.joint_count(), 31);
  ASSERT_EQ(walk.clips.size(), 1u);
  EXPECT_NEAR(walk.clips[0].duration, 2751 / 120.0, 1e-4);
}

TEST_F(GltfCli, InfoCountsMeshesInfluencesSkinsAndClips) {
  const Result r = run({"info", "--json", data("skinned/gltf/Robot/robot.glb")});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["meshes"], 19);
  EXPECT_EQ(info["vertices"], 7218);
  EXPECT_EQ(info["triangles"], 3238);
  EXPECT_EQ(info["skins"], 1);
  EXPECT_EQ(info["influences"], nlohmann::json({{"1", 6466}, {"2", 272}, {"3", 242}, {"4", 238}}));
  ASSERT_EQ(info["clips"].size(), 14u);
  EXPECT_EQ(info["clips"][0]["name"], "Robot_Dance");
  EXPECT_NEAR(info["clips"][0]["duration"].get<double>(), 3.3333333, 1e-6);
  const Result text = run({"info", data("skinned/gltf/Robot/robot.glb")});
  EXPECT_NE(text.out.find("meshes:     19 (7218 vertices, 3238 triangles, 1 skin)"), std::string::npos) << text.out;
}

}  // namespace
}  // namespace marionette
