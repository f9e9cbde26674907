// format_glb read back by read_gltf: the same joints and rest transforms, the same clip samples and skinned
// vertices within 1e-5, for every glTF file of the shared data, a BVH file and the built-in character.
#include "marionette/gltf/gltf_writer.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "marionette/character/character.hpp"
#include "marionette/gltf/gltf_reader.hpp"
#include "marionette/io/file.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skinning/reference_skinning.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;

GltfFile round_trip(const Character& c) { return parse_gltf(format_glb(c.skeleton, c.meshes, c.clips), "x.glb", "."); }

void expect_same_skeleton(const Skeleton& a, const Skeleton& b) {
  ASSERT_EQ(a.joint_count(), b.joint_count());
  for (int j = 0; j < a.joint_count(); ++j) {
    const Joint &x = a.joint(j), &y = b.joint(j);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent) << x.name;
    // Node transforms are JSON numbers, written in shortest round-trip form: exact, but for the reader's
    // renormalisation of rotations.
    EXPECT_EQ(x.offset, y.offset) << x.name;
    EXPECT_LT((x.rest_rotation.coeffs() - y.rest_rotation.coeffs()).cwiseAbs().maxCoeff(), 1e-15) << x.name;
    EXPECT_EQ(x.rest_scale, y.rest_scale) << x.name;
  }
}

// Joint world transforms of `clip` at `time`, or of the rest pose without a clip.
std::vector<Transform> world_at(const Skeleton& s, const Clip* clip, double time) {
  Pose pose = rest_pose(s);
  if (clip) ClipPlayer(s, *clip).sample(time, WrapMode::Clamp, pose);
  std::vector<Transform> model(s.joint_count());
  LocalToModelJob{&s, &pose, Transform::Identity(), model}.run();
  return model;
}

double largest_difference(const std::vector<Transform>& a, const std::vector<Transform>& b) {
  double d = 0.0;
  for (std::size_t j = 0; j < a.size(); ++j) d = std::max(d, (a[j].matrix() - b[j].matrix()).cwiseAbs().maxCoeff());
  return d;
}

std::vector<Eigen::Vector3d> skinned(const SkinnedMesh& mesh, const std::vector<Transform>& model) {
  std::vector<Transform> matrices(model.size());
  SkinningMatricesJob{model, mesh.inverse_bind, matrices}.run();
  std::vector<Eigen::Vector3d> positions(mesh.vertex_count()), normals(mesh.vertex_count());
  reference_skinning(SkinningMethod::Linear, mesh, matrices, positions, normals);
  return positions;
}

// Clip samples and skinned vertices agree within `tolerance` (float32 keys and vertices in the file) at the
// start, the end and two times between keys.
void expect_same_motion(const Character& c, const GltfFile& back, double tolerance) {
  ASSERT_EQ(back.clips.size(), c.clips.size());
  ASSERT_EQ(back.meshes.size(), c.meshes.size());
  std::vector<Clip> clips;
  for (const RawTrackClip& k : back.clips) clips.push_back({k});
  for (std::size_t i = 0; i <= clips.size(); ++i) {
    const bool rest = i == clips.size();
    const double duration = rest ? 0.0 : c.clips[i].duration();
    if (!rest) {
      EXPECT_EQ(clips[i].name(), c.clips[i].name());
    }
    for (double f : {0.0, 0.317, 0.781, 1.0}) {
      const std::vector<Transform> a = world_at(c.skeleton, rest ? nullptr : &c.clips[i], f * duration);
      const std::vector<Transform> b = world_at(back.skeleton, rest ? nullptr : &clips[i], f * duration);
      EXPECT_LT(largest_difference(a, b), tolerance) << (rest ? "rest pose" : c.clips[i].name()) << " at " << f;
      for (std::size_t m = 0; m < c.meshes.size(); ++m) {
        const std::vector<Eigen::Vector3d> pa = skinned(c.meshes[m], a), pb = skinned(back.meshes[m], b);
        double d = 0.0;
        for (std::size_t v = 0; v < pa.size(); ++v) d = std::max(d, (pa[v] - pb[v]).cwiseAbs().maxCoeff());
        EXPECT_LT(d, tolerance) << c.meshes[m].name << " at " << f;
      }
    }
  }
}

void expect_same_meshes(const std::vector<SkinnedMesh>& a, const std::vector<SkinnedMesh>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t m = 0; m < a.size(); ++m) {
    EXPECT_EQ(a[m].name, b[m].name);
    EXPECT_EQ(a[m].positions, b[m].positions) << a[m].name;
    // Renormalised again by the reader: float rounding.
    ASSERT_EQ(a[m].normals.size(), b[m].normals.size()) << a[m].name;
    for (std::size_t v = 0; v < a[m].normals.size(); ++v)
      EXPECT_LT((a[m].normals[v] - b[m].normals[v]).cwiseAbs().maxCoeff(), 1e-6f) << a[m].name << " " << v;
    EXPECT_EQ(a[m].uvs, b[m].uvs) << a[m].name;
    EXPECT_EQ(a[m].triangles, b[m].triangles) << a[m].name;
    EXPECT_EQ(a[m].influences_per_vertex, b[m].influences_per_vertex) << a[m].name;
    EXPECT_EQ(a[m].joints, b[m].joints) << a[m].name;
    ASSERT_EQ(a[m].weights.size(), b[m].weights.size()) << a[m].name;
    for (std::size_t i = 0; i < a[m].weights.size(); ++i)  // renormalised again: float rounding
      EXPECT_NEAR(a[m].weights[i], b[m].weights[i], 1e-6f) << a[m].name << " " << i;
  }
}

class GltfRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(GltfRoundTrip, ReadsBackTheSameCharacter) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const Character c = load_character(testing::shared_data(GetParam()).string());
  const GltfFile back = round_trip(c);
  expect_same_skeleton(c.skeleton, back.skeleton);
  expect_same_meshes(c.meshes, back.meshes);
  expect_same_motion(c, back, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(SharedData, GltfRoundTrip,
                         ::testing::Values("skinned/gltf/BrainStem/BrainStem.glb",
                                           "skinned/gltf/CesiumMan/cesium_man.gltf", "skinned/gltf/Fox/Fox.glb",
                                           "skinned/gltf/Greenman/greenman.glb", "skinned/gltf/QuadSkin/quad_skin.glb",
                                           "skinned/gltf/RiggedFigure/RiggedFigure.glb",
                                           "skinned/gltf/RiggedSimple/rigged_simple.gltf",
                                           "skinned/gltf/Robot/robot.glb", "skinned/gltf/SimpleSkin/simple_skin.gltf"),
                         [](const auto& test) { return fs::path(test.param).stem().string(); });

// BVH motion becomes LINEAR tracks at the frame times: the same poses at and between frames. Positions are in
// centimetres, float32 in the file.
TEST(GltfRoundTripBvh, ChannelClipsBecomeLinearTracks) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const Character c = load_character(testing::shared_data("bvh/misc/mocapbank_test_mocapbank.bvh").string());
  const GltfFile back = round_trip(c);
  expect_same_skeleton(c.skeleton, back.skeleton);
  ASSERT_EQ(back.clips.size(), 1u);
  EXPECT_NEAR(back.clips[0].duration, c.clips[0].duration(), 1e-6);
  expect_same_motion(c, back, 2e-4);
}

TEST(GltfRoundTripBvh, TheBuiltInCharacter) {
  const Character c = load_character("builtin:");
  const GltfFile back = round_trip(c);
  expect_same_skeleton(c.skeleton, back.skeleton);
  expect_same_meshes(c.meshes, back.meshes);
  expect_same_motion(c, back, 1e-4);
}

std::uint32_t u32_at(const std::string& bytes, std::size_t offset) {
  std::uint32_t v;
  std::memcpy(&v, bytes.data() + offset, 4);
  return v;
}

TEST(GltfWriter, WritesAValidGlbContainer) {
  const Character c = load_character("builtin:");
  const std::string glb = format_glb(c.skeleton, c.meshes, c.clips);
  ASSERT_GE(glb.size(), 28u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_EQ(u32_at(glb, 4), 2u);
  EXPECT_EQ(u32_at(glb, 8), glb.size());
  const std::uint32_t json_length = u32_at(glb, 12);
  EXPECT_EQ(u32_at(glb, 16), 0x4E4F534Au);
  EXPECT_EQ(json_length % 4, 0u);
  const nlohmann::json doc = nlohmann::json::parse(glb.substr(20, json_length));
  const std::size_t bin = 20 + json_length;
  EXPECT_EQ(u32_at(glb, bin + 4), 0x004E4942u);
  EXPECT_EQ(u32_at(glb, bin), doc["buffers"][0]["byteLength"].get<std::uint32_t>());
  EXPECT_EQ(bin + 8 + u32_at(glb, bin), glb.size());
  EXPECT_EQ(doc["asset"]["version"], "2.0");
  // glTF requires bounds on POSITION and on animation inputs.
  for (const auto& mesh : doc.value("meshes", nlohmann::json::array()))
    EXPECT_TRUE(doc["accessors"][mesh["primitives"][0]["attributes"]["POSITION"].get<int>()].contains("min"));
  ASSERT_TRUE(doc.contains("animations"));
  for (const auto& animation : doc["animations"])
    for (const auto& sampler : animation["samplers"])
      EXPECT_TRUE(doc["accessors"][sampler["input"].get<int>()].contains("max"));
}

TEST(GltfWriter, EveryFourInfluencesTakeOneMoreSet) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const Character c = load_character(testing::shared_data("skinned/gltf/QuadSkin/quad_skin.glb").string());
  const std::string glb = format_glb(c.skeleton, c.meshes, c.clips);
  const nlohmann::json doc = nlohmann::json::parse(glb.substr(20, u32_at(glb, 12)));
  const auto& attributes = doc["meshes"][0]["primitives"][0]["attributes"];
  // QuadSkin's vertices have up to 10 influences: three sets.
  EXPECT_TRUE(attributes.contains("JOINTS_2"));
  EXPECT_TRUE(attributes.contains("WEIGHTS_2"));
  EXPECT_FALSE(attributes.contains("JOINTS_3"));
}

TEST(GltfWriter, WritesAtomically) {
  const fs::path dir = fs::temp_directory_path() / ("marionette-gltf-writer-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path path = dir / "out.glb";
  write_file_atomically(path, "old");
  const Character c = load_character("builtin:");
  write_glb(path, c.skeleton, c.meshes, c.clips);
  EXPECT_EQ(read_file(path), format_glb(c.skeleton, c.meshes, c.clips));
  for (const auto& entry : fs::directory_iterator(dir)) EXPECT_EQ(entry.path().filename(), "out.glb");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace marionette
