// glTF features the shared files lack, in small files written here: an external .bin buffer, strips, fans,
// non-indexed triangles, normalized integer weights, sparse accessors, STEP and CUBICSPLINE tracks, meshes
// without a skin, skins without inverse bind matrices, mirroring matrices, and what is left out with a warning.
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "marionette/animation/clip.hpp"
#include "marionette/gltf/gltf_reader.hpp"
#include "marionette/io/file.hpp"
#include "marionette/math/transform.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr int kUnsignedByte = 5121, kUnsignedShort = 5123, kFloat = 5126;

// A glTF file written by hand: its JSON and one external buffer. Starts as two joints, "hip" at the origin and
// "knee" 1 above it, and a node "mesh" that will hold mesh 0 with skin 0 (both joints).
class GltfBuilder {
 public:
  GltfBuilder() {
    doc_ = {{"asset", {{"version", "2.0"}}},
            {"scene", 0},
            {"scenes", {{{"nodes", {0, 2}}}}},
            {"nodes",
             {{{"name", "hip"}, {"children", {1}}},
              {{"name", "knee"}, {"translation", {0, 1, 0}}},
              {{"name", "mesh"}, {"mesh", 0}, {"skin", 0}}}},
            {"skins", {{{"joints", {0, 1}}}}},
            {"accessors", json::array()},
            {"bufferViews", json::array()}};
  }

  json& doc() { return doc_; }

  // Appends `values` to the buffer (4-byte aligned) as a bufferView and an accessor; returns the accessor.
  template <class T>
  int accessor(const std::vector<T>& values, const char* type, int component_type, bool normalized = false) {
    bin_.append((4 - bin_.size() % 4) % 4, '\0');
    doc_["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", values.size() * sizeof(T)}});
    bin_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
    const int components = std::string(type) == "SCALAR" ? 1 : type[3] - '0';
    doc_["accessors"].push_back({{"bufferView", doc_["bufferViews"].size() - 1},
                                 {"componentType", component_type},
                                 {"normalized", normalized},
                                 {"count", values.size() / components},
                                 {"type", type}});
    return static_cast<int>(doc_["accessors"].size()) - 1;
  }

  // Mesh 0 with one primitive: `positions`, every vertex weighed fully by joint 0, plus `extra` members.
  void mesh(const std::vector<float>& positions, const json& extra = json::object()) {
    const std::size_t n = positions.size() / 3;
    std::vector<std::uint8_t> joints(4 * n, 0);
    std::vector<float> weights(4 * n, 0.0f);
    for (std::size_t v = 0; v < n; ++v) weights[4 * v] = 1.0f;
    json primitive = {{"attributes",
                       {{"POSITION", accessor(positions, "VEC3", kFloat)},
                        {"JOINTS_0", accessor(joints, "VEC4", kUnsignedByte)},
                        {"WEIGHTS_0", accessor(weights, "VEC4", kFloat)}}}};
    primitive.update(extra);
    doc_["meshes"] = {{{"primitives", {primitive}}}};
  }

  // Writes f.gltf and f.bin into a fresh folder and reads them back.
  GltfFile read() {
    // One folder per process and test: ctest runs the tests of this binary in parallel processes.
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path dir = fs::temp_directory_path() / ("marionette-gltf-features-" + std::to_string(::getpid()) + "-" +
                                                      test->test_suite_name() + "." + test->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    doc_["buffers"] = {{{"uri", "f.bin"}, {"byteLength", bin_.size()}}};
    write_file_atomically(dir / "f.bin", bin_);
    write_file_atomically(dir / "f.gltf", doc_.dump());
    GltfFile f = read_gltf(dir / "f.gltf");
    fs::remove_all(dir);
    return f;
  }

 private:
  json doc_;
  std::string bin_;
};

const std::vector<float> kSquare = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};

using Triangles = std::vector<std::array<std::uint32_t, 3>>;

TEST(GltfFeatures, StripsFansAndUnindexedTrianglesBecomeTriangles) {
  const std::vector<std::uint16_t> order = {0, 1, 2, 3};
  GltfBuilder strip;
  strip.mesh(kSquare, {{"mode", 5}, {"indices", strip.accessor(order, "SCALAR", kUnsignedShort)}});
  EXPECT_EQ(strip.read().meshes[0].triangles, (Triangles{{0, 1, 2}, {1, 3, 2}}));  // every other one flipped
  GltfBuilder fan;
  fan.mesh(kSquare, {{"mode", 6}, {"indices", fan.accessor(order, "SCALAR", kUnsignedShort)}});
  EXPECT_EQ(fan.read().meshes[0].triangles, (Triangles{{1, 2, 0}, {2, 3, 0}}));
  GltfBuilder unindexed;
  unindexed.mesh({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
  EXPECT_EQ(unindexed.read().meshes[0].triangles, (Triangles{{0, 1, 2}, {3, 4, 5}}));
}

TEST(GltfFeatures, NormalizedIntegerWeightsAndSeveralSets) {
  GltfBuilder b;
  b.mesh({0, 0, 0, 1, 0, 0, 0, 1, 0});
  json& attributes = b.doc()["meshes"][0]["primitives"][0]["attributes"];
  // Vertex 0: 128/255 on joint 0 and 127/255 on joint 1; vertex 1 all on joint 1; vertex 2 half each, by a
  // second set in UNSIGNED_SHORT.
  attributes["JOINTS_0"] =
      b.accessor(std::vector<std::uint8_t>{0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0}, "VEC4", kUnsignedByte);
  attributes["WEIGHTS_0"] =
      b.accessor(std::vector<std::uint8_t>{128, 127, 0, 0, 255, 0, 0, 0, 0, 0, 0, 0}, "VEC4", kUnsignedByte, true);
  attributes["JOINTS_1"] = b.accessor(std::vector<std::uint16_t>(12, 1), "VEC4", kUnsignedShort);
  attributes["WEIGHTS_1"] =
      b.accessor(std::vector<std::uint16_t>{0, 0, 0, 0, 0, 0, 0, 0, 65535, 0, 0, 0}, "VEC4", kUnsignedShort, true);
  const SkinnedMesh mesh = b.read().meshes[0];
  ASSERT_EQ(mesh.influences_per_vertex, 2);
  EXPECT_NEAR(mesh.vertex_weights(0)[0], 128.0f / 255.0f, 1e-6f);
  EXPECT_NEAR(mesh.vertex_weights(0)[1], 127.0f / 255.0f, 1e-6f);
  EXPECT_EQ(mesh.vertex_joints(1)[0], 1);
  EXPECT_EQ(mesh.vertex_weights(1)[0], 1.0f);
  // Vertex 2: joint 0 at weight 0 in set 0 and joint 1 at 1 in set 1.
  EXPECT_EQ(mesh.vertex_joints(2)[0], 1);
  EXPECT_EQ(mesh.vertex_weights(2)[0], 1.0f);
}

TEST(GltfFeatures, SparseAccessorsReplaceListedElements) {
  GltfBuilder b;
  b.mesh({0, 0, 0, 1, 0, 0, 0, 1, 0});
  // POSITION: zeros (no bufferView) but for vertices 1 and 2.
  const int indices = b.accessor(std::vector<std::uint16_t>{1, 2}, "SCALAR", kUnsignedShort);
  const int values = b.accessor(std::vector<float>{5, 6, 7, 8, 9, 10}, "VEC3", kFloat);
  json& positions = b.doc()["accessors"][0];
  positions.erase("bufferView");
  positions["sparse"] = {
      {"count", 2},
      {"indices", {{"bufferView", b.doc()["accessors"][indices]["bufferView"]}, {"componentType", kUnsignedShort}}},
      {"values", {{"bufferView", b.doc()["accessors"][values]["bufferView"]}}}};
  const SkinnedMesh mesh = b.read().meshes[0];
  EXPECT_EQ(mesh.positions, (std::vector<Eigen::Vector3f>{{0, 0, 0}, {5, 6, 7}, {8, 9, 10}}));
}

TEST(GltfFeatures, StepAndCubicSplineTracks) {
  GltfBuilder b;
  b.mesh({0, 0, 0, 1, 0, 0, 0, 1, 0});
  const int times = b.accessor(std::vector<float>{0, 1}, "SCALAR", kFloat);
  const int steps = b.accessor(std::vector<float>{0, 1, 0, 0, 3, 0}, "VEC3", kFloat);
  // CUBICSPLINE: in-tangent, value, out-tangent per key; zero tangents, identity to 90 degrees about z.
  const float h = 0.70710678f;
  const int cubic = b.accessor(std::vector<float>{0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0,  //
                                                  0, 0, 0, 0, 0, 0, h, h, 0, 0, 0, 0},
                               "VEC4", kFloat);
  b.doc()["animations"] = {{{"name", "bend"},
                            {"samplers",
                             {{{"input", times}, {"output", steps}, {"interpolation", "STEP"}},
                              {{"input", times}, {"output", cubic}, {"interpolation", "CUBICSPLINE"}}}},
                            {"channels",
                             {{{"sampler", 0}, {"target", {{"node", 1}, {"path", "translation"}}}},
                              {{"sampler", 1}, {"target", {{"node", 1}, {"path", "rotation"}}}}}}}};
  const GltfFile f = b.read();
  ASSERT_EQ(f.clips.size(), 1u);
  const RawJointTracks& knee = f.clips[0].joints[1];
  EXPECT_EQ(knee.translation.interpolation, TrackInterpolation::Step);
  EXPECT_EQ(knee.rotation.interpolation, TrackInterpolation::CubicSpline);
  EXPECT_EQ(knee.rotation.values.size(), 6u);
  const Clip clip{f.clips[0]};
  Pose pose(f.skeleton.joint_count());
  ClipPlayer(f.skeleton, clip).sample(0.5, WrapMode::Clamp, pose);
  EXPECT_EQ(pose.translations[1], Eigen::Vector3d(0, 1, 0));
  // Zero tangents at u = 1/2: the normalised mean of the two keys, 45 degrees.
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitZ()));
  EXPECT_GT(std::abs(pose.rotations[1].dot(expected)), 1.0 - 1e-7);
}

TEST(GltfFeatures, AMeshWithoutASkinFollowsItsNode) {
  GltfBuilder b;
  b.mesh({0, 0, 0, 1, 0, 0, 0, 1, 0});
  json& mesh_node = b.doc()["nodes"][2];
  mesh_node.erase("skin");
  mesh_node["translation"] = {0, 0, 5};
  b.doc().erase("skins");
  b.doc()["meshes"][0]["primitives"][0]["attributes"].erase("JOINTS_0");
  b.doc()["meshes"][0]["primitives"][0]["attributes"].erase("WEIGHTS_0");
  const GltfFile f = b.read();
  ASSERT_EQ(f.skeleton.joint_count(), 3);  // the mesh node places the mesh: a joint
  const int node = *f.skeleton.find("mesh");
  const SkinnedMesh& m = f.meshes[0];
  EXPECT_EQ(m.influences_per_vertex, 1);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) EXPECT_EQ(m.vertex_joints(v)[0], node);
  EXPECT_TRUE(m.inverse_bind[node].matrix().isIdentity(0.0));
  EXPECT_EQ(f.skeleton.joint(node).offset, Eigen::Vector3d(0, 0, 5));
}

TEST(GltfFeatures, ASkinWithoutInverseBindMatricesUsesTheIdentity) {
  GltfBuilder b;
  b.mesh({0, 0, 0, 1, 0, 0, 0, 1, 0});
  const GltfFile f = b.read();
  ASSERT_EQ(f.skeleton.joint_count(), 2);  // the skinned mesh's node is no joint
  for (const Transform& t : f.meshes[0].inverse_bind) EXPECT_TRUE(t.matrix().isIdentity(0.0));
}

TEST(GltfFeatures, AMirroringMatrixKeepsItsWorldTransform) {
  GltfBuilder b;
  b.mesh({0, 0, 0, 1, 0, 0, 0, 1, 0});
  // Column-major: x -> -2x, then 90 degrees about z, translation (1, 2, 3).
  const std::vector<double> m = {0, -2, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1};
  b.doc()["nodes"][1].erase("translation");
  b.doc()["nodes"][1]["matrix"] = m;
  const GltfFile f = b.read();
  const Pose rest = rest_pose(f.skeleton);
  std::vector<Transform> model(f.skeleton.joint_count());
  LocalToModelJob{&f.skeleton, &rest, Transform::Identity(), model}.run();
  const Eigen::Matrix4d expected = Eigen::Map<const Eigen::Matrix4d>(m.data());
  EXPECT_LT((model[1].matrix() - expected.topRows<3>()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(GltfFeatures, WhatIsLeftOutIsWarnedAbout) {
  GltfBuilder b;
  b.mesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, {{"targets", {{{"POSITION", 0}}}}});
  json points = b.doc()["meshes"][0]["primitives"][0];
  points["mode"] = 0;
  points.erase("targets");
  b.doc()["meshes"][0]["primitives"].push_back(points);
  b.doc()["nodes"][1]["name"] = "hip";
  const int times = b.accessor(std::vector<float>{0, 1}, "SCALAR", kFloat);
  const int weights = b.accessor(std::vector<float>{0, 1}, "SCALAR", kFloat);
  b.doc()["animations"] = {{{"samplers", {{{"input", times}, {"output", weights}}}},
                            {"channels", {{{"sampler", 0}, {"target", {{"node", 2}, {"path", "weights"}}}}}}}};
  const GltfFile f = b.read();
  EXPECT_EQ(f.meshes.size(), 1u);
  EXPECT_TRUE(f.skeleton.find("hip_2"));
  const std::string all = nlohmann::json(f.warnings).dump();
  EXPECT_NE(all.find("meshes[0].primitives[0]: 1 morph targets ignored"), std::string::npos) << all;
  EXPECT_NE(all.find("meshes[0].primitives[1]: points and lines are not skinned"), std::string::npos) << all;
  EXPECT_NE(all.find("animations[0]: 1 morph-target weights channels ignored"), std::string::npos) << all;
  EXPECT_NE(all.find("nodes[1].name: \\\"hip\\\" is used twice; this joint is \\\"hip_2\\\""), std::string::npos)
      << all;
}

TEST(GltfFeatures, WithoutScenesEveryRootIsRead) {
  GltfBuilder b;
  b.mesh({0, 0, 0, 1, 0, 0, 0, 1, 0});
  b.doc().erase("scene");
  b.doc().erase("scenes");
  b.doc()["nodes"].push_back({{"name", "lamp"}});
  const GltfFile f = b.read();
  EXPECT_EQ(f.skeleton.joint_count(), 3);
  EXPECT_TRUE(f.skeleton.find("lamp"));
  EXPECT_EQ(f.meshes.size(), 1u);
}

}  // namespace
}  // namespace marionette
