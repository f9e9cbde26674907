// The glTF files in ../shared/data/skinned/gltf: mesh, vertex, triangle and clip counts and durations read
// straight from each file's JSON (accessor counts, animation sampler bounds), none through the reader; joints
// and influences (which need the buffers) computed independently beforehand and hard-coded.
#include "marionette/gltf/gltf_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "marionette/animation/clip.hpp"
#include "marionette/io/file.hpp"
#include "marionette/math/transform.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skinning/reference_skinning.hpp"
#include "skinning/skinning_fixtures.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

struct Expected {
  const char* path;
  int joints;      // nodes in the skeleton (skinned-mesh-only leaf nodes left out)
  int influences;  // the most non-zero influences of a vertex (BrainStem's parts are rigid)
};

const std::vector<Expected>& expected_files() {
  static const std::vector<Expected> files = {
      {"skinned/gltf/BrainStem/BrainStem.glb", 20, 1},
      {"skinned/gltf/CesiumMan/cesium_man.gltf", 21, 4},
      {"skinned/gltf/Fox/Fox.glb", 25, 4},
      {"skinned/gltf/Greenman/greenman.glb", 13, 4},
      {"skinned/gltf/QuadSkin/quad_skin.glb", 22, 10},
      {"skinned/gltf/RiggedFigure/RiggedFigure.glb", 21, 4},
      {"skinned/gltf/RiggedSimple/rigged_simple.gltf", 4, 2},
      {"skinned/gltf/Robot/robot.glb", 44, 4},
      {"skinned/gltf/SimpleSkin/simple_skin.gltf", 3, 2},
  };
  return files;
}

// What a file's JSON (a .glb's JSON chunk) declares: its triangle primitives as the mesh nodes place them,
// their vertices (POSITION accessor counts) and triangles (index counts / 3), and each animation's name and
// duration (the largest "max" of its samplers' input accessors).
struct DeclaredCounts {
  int meshes = 0;
  std::size_t vertices = 0, triangles = 0;
  std::vector<std::pair<std::string, double>> clips;
};

DeclaredCounts declared_counts(const std::filesystem::path& path) {
  std::string text = read_file(path);
  if (path.extension() == ".glb") {
    std::uint32_t json_length = 0;  // the first chunk's length, after the 12-byte header
    std::memcpy(&json_length, text.data() + 12, sizeof json_length);
    text = text.substr(20, json_length);
  }
  const nlohmann::json doc = nlohmann::json::parse(text);
  const nlohmann::json& accessors = doc.at("accessors");
  DeclaredCounts counts;
  for (const nlohmann::json& node : doc.value("nodes", nlohmann::json::array())) {
    if (!node.contains("mesh")) continue;
    const nlohmann::json& mesh = doc.at("meshes").at(node.at("mesh").get<std::size_t>());
    for (const nlohmann::json& primitive : mesh.at("primitives")) {
      if (primitive.value("mode", 4) != 4) continue;
      const auto count_of = [&](const nlohmann::json& accessor) {
        return accessors.at(accessor.get<std::size_t>()).at("count").get<std::size_t>();
      };
      const std::size_t vertices = count_of(primitive.at("attributes").at("POSITION"));
      const std::size_t corners = primitive.contains("indices") ? count_of(primitive.at("indices")) : vertices;
      ++counts.meshes;
      counts.vertices += vertices;
      counts.triangles += corners / 3;
    }
  }
  for (const nlohmann::json& animation : doc.value("animations", nlohmann::json::array())) {
    double duration = 0.0;
    for (const nlohmann::json& sampler : animation.at("samplers"))
      duration = std::max(duration, accessors.at(sampler.at("input").get<std::size_t>()).at("max").at(0).get<double>());
    counts.clips.emplace_back(animation.value("name", fmt::format("animation_{}", counts.clips.size())), duration);
  }
  return counts;
}

class GltfSharedFile : public ::testing::TestWithParam<Expected> {};

TEST_P(GltfSharedFile, LoadsWithTheRightCounts) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const Expected& e = GetParam();
  const GltfFile f = read_gltf(testing::shared_data(e.path));
  const DeclaredCounts declared = declared_counts(testing::shared_data(e.path));
  EXPECT_EQ(f.skeleton.joint_count(), e.joints);
  ASSERT_EQ(static_cast<int>(f.meshes.size()), declared.meshes);
  std::size_t vertices = 0, triangles = 0;
  int influences = 0;
  for (const SkinnedMesh& m : f.meshes) {
    vertices += m.vertex_count();
    triangles += m.triangles.size();
    influences = std::max(influences, m.influences_per_vertex);
    EXPECT_EQ(m.joint_count(), static_cast<std::size_t>(e.joints)) << m.name;
    EXPECT_EQ(m.normals.size(), m.vertex_count()) << m.name;
  }
  EXPECT_EQ(vertices, declared.vertices);
  EXPECT_EQ(triangles, declared.triangles);
  EXPECT_EQ(influences, e.influences);
  ASSERT_EQ(f.clips.size(), declared.clips.size());
  for (std::size_t c = 0; c < declared.clips.size(); ++c) {
    EXPECT_EQ(f.clips[c].name, declared.clips[c].first);
    // Key times are float32 in the file.
    EXPECT_NEAR(f.clips[c].duration, declared.clips[c].second, 1e-6) << f.clips[c].name;
    EXPECT_EQ(validate_track_clip(f.clips[c], f.skeleton.joint_count()), "");
  }
}

INSTANTIATE_TEST_SUITE_P(SharedData, GltfSharedFile, ::testing::ValuesIn(expected_files()), [](const auto& test) {
  std::string name = std::filesystem::path(test.param.path).stem().string();
  std::replace_if(
      name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
  return name;
});

GltfFile load(const std::string& relative) { return read_gltf(testing::shared_data(relative)); }

// World positions of mesh m's vertices, the skeleton posed by clip `clip` at `time`, in double precision.
std::vector<Eigen::Vector3d> skinned(const GltfFile& f, std::size_t m, std::size_t clip, double time,
                                     SkinningMethod method = SkinningMethod::Linear) {
  const Clip c{f.clips.at(clip)};
  Pose pose(f.skeleton.joint_count());
  ClipPlayer(f.skeleton, c).sample(time, WrapMode::Clamp, pose);
  std::vector<Transform> model(f.skeleton.joint_count()), matrices(f.skeleton.joint_count());
  LocalToModelJob{&f.skeleton, &pose, Transform::Identity(), model}.run();
  SkinningMatricesJob{model, f.meshes.at(m).inverse_bind, matrices}.run();
  std::vector<Eigen::Vector3d> positions(f.meshes[m].vertex_count()), normals(f.meshes[m].vertex_count());
  reference_skinning(method, f.meshes[m], matrices, positions, normals);
  return positions;
}

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tolerance) {
  EXPECT_LT((actual - expected).norm(), tolerance)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

// simple_skin.gltf: joints node 1 (at y = 1) and its child node 2, whose z rotation is animated; both inverse
// bind matrices translate by (-0.5, -1, 0); vertex 9 (1, 2, 0) follows node 2 only, vertex 4 (0, 1, 0) both
// half and half. At t = 1 s the key is (0, 0, 0.707, 0.707): 90 degrees, (x, y) -> (-y, x). So
// v9 = (0, 1, 0) + R (0.5, 1, 0) = (-1, 1.5, 0) and v4 = ((-0.5, 1, 0) + ((0, 1, 0) + R (-0.5, 0, 0))) / 2.
TEST(GltfKnownAnswer, SimpleSkinByHand) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const GltfFile f = load("skinned/gltf/SimpleSkin/simple_skin.gltf");
  const std::vector<Eigen::Vector3d> at_1 = skinned(f, 0, 0, 1.0);
  expect_near(at_1[0], {-0.5, 0.0, 0.0}, 1e-6);
  expect_near(at_1[4], {-0.25, 0.75, 0.0}, 1e-6);
  expect_near(at_1[9], {-1.0, 1.5, 0.0}, 1e-6);
  // Halfway to the 0.5 s key (0, 0, 0.383, 0.924): slerp to 22.5 degrees, from a separate Python evaluation
  // of the file's accessors.
  const std::vector<Eigen::Vector3d> at_quarter = skinned(f, 0, 0, 0.25);
  expect_near(at_quarter[4], {-0.480946313333407, 0.9042722592050361, 0.0}, 1e-6);
  expect_near(at_quarter[9], {0.07898166348695779, 2.115240734923556, 0.0}, 1e-6);
  // One influence: dual quaternions move the vertex as linear blending does.
  expect_near(skinned(f, 0, 0, 1.0, SkinningMethod::DualQuaternion)[9], {-1.0, 1.5, 0.0}, 1e-6);
}

// rigged_simple.gltf: two bones under matrix nodes (Z_UP, Armature, Bone), Bone.001's TRS animated; expected
// positions from a separate Python evaluation of the file (node matrices, LINEAR sampling, LBS).
TEST(GltfKnownAnswer, RiggedSimpleAgainstAnIndependentEvaluation) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const GltfFile f = load("skinned/gltf/RiggedSimple/rigged_simple.gltf");
  const std::vector<Eigen::Vector3d> at_1 = skinned(f, 0, 0, 1.0);
  expect_near(at_1[0], {-4.371138070706215e-08, -4.575077056884766, 0.9999995827674866}, 1e-5);
  expect_near(at_1[50], {-0.4595910373565257, 0.07248998891108248, 0.09547487107083028}, 1e-5);
  expect_near(at_1[100], {2.6333272322571255, 3.762089773141821, 0.4158195173382109}, 1e-5);
  expect_near(at_1[159], {2.344239955132465, 3.949417374692151, 0.41581980292500015}, 1e-5);
  const std::vector<Eigen::Vector3d> at_13 = skinned(f, 0, 0, 1.3);
  expect_near(at_13[50], {-0.4674308591828998, 0.05814210305514759, 0.09547487070269606}, 1e-5);
  expect_near(at_13[100], {2.1520751182571956, 4.0538025457983515, 0.4158194951060363}, 1e-5);
}

TEST(GltfSharedData, QuadSkinKeepsAllItsInfluencesOnTheCpu) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const GltfFile f = load("skinned/gltf/QuadSkin/quad_skin.glb");
  ASSERT_EQ(f.meshes.size(), 1u);
  const SkinnedMesh& mesh = f.meshes[0];
  // Three JOINTS/WEIGHTS sets (12 slots), at most 10 weights of a vertex not zero: all kept.
  EXPECT_EQ(mesh.influences_per_vertex, 10);
  EXPECT_TRUE(std::none_of(f.warnings.begin(), f.warnings.end(),
                           [](const std::string& w) { return w.find("influences") != std::string::npos; }));
  // Vertex 0 has ten non-zero weights, all kept.
  const auto w = mesh.vertex_weights(0);
  EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-6);
  EXPECT_GT(w[9], 0.0f);
  // With the joints turned, the CPU job skins as the reference does with every influence, and the eight
  // heaviest alone (the GPU's) would not.
  SkinnedMesh eight = mesh;
  eight.influences_per_vertex = kGpuInfluences;
  eight.joints.clear();
  eight.weights.clear();
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    eight.joints.insert(eight.joints.end(), mesh.vertex_joints(v).begin(), mesh.vertex_joints(v).begin() + 8);
    eight.weights.insert(eight.weights.end(), mesh.vertex_weights(v).begin(), mesh.vertex_weights(v).begin() + 8);
  }
  std::vector<std::string> warnings;
  ASSERT_EQ(validate_skinned_mesh(eight, warnings), std::nullopt);  // renormalises
  const std::vector<Transform> pose =
      testing::moderate_pose(static_cast<int>(mesh.joint_count()), 5, std::numbers::pi / 4);
  for (SkinningMethod method : {SkinningMethod::Linear, SkinningMethod::DualQuaternion}) {
    const testing::Skinned expected = testing::skin(testing::Implementation::Reference, method, mesh, pose);
    const testing::Skinned cpu = testing::skin(testing::Implementation::Fast, method, mesh, pose);
    EXPECT_LT(testing::relative_error(cpu.positions, expected.positions), 1e-5);
    EXPECT_LT(testing::relative_error(cpu.normals, expected.normals), 1e-5);
    const testing::Skinned cut = testing::skin(testing::Implementation::Reference, method, eight, pose);
    EXPECT_GT(testing::relative_error(cut.positions, expected.positions), 1e-3);
  }
}

TEST(GltfSharedData, MissingNormalsAreComputedSmoothAndUnit) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  for (const char* path : {"skinned/gltf/Fox/Fox.glb", "skinned/gltf/SimpleSkin/simple_skin.gltf"}) {
    const GltfFile f = load(path);
    for (const SkinnedMesh& m : f.meshes) {
      ASSERT_EQ(m.normals.size(), m.vertex_count()) << path;
      for (const Eigen::Vector3f& n : m.normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-5f) << path;
    }
  }
  // simple_skin is a flat strip in z = 0, counter-clockwise seen from +z.
  const GltfFile strip = load("skinned/gltf/SimpleSkin/simple_skin.gltf");
  for (const Eigen::Vector3f& n : strip.meshes[0].normals) EXPECT_LT((n - Eigen::Vector3f(0, 0, 1)).norm(), 1e-6f);
}

TEST(GltfSharedData, BrainStemDracoDecodesWithinItsAccessorBounds) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const GltfFile f = load("skinned/gltf/BrainStem/BrainStem.glb");
  ASSERT_EQ(f.meshes.size(), 59u);
  // meshes[0].primitives[0]: accessors[80] declares these bounds for the (uncompressed) positions.
  const Eigen::Vector3f lo(-0.27433979511260986f, -0.15003690123558044f, 1.0480209589004517f);
  const Eigen::Vector3f hi(0.27433979511260986f, -0.03274767845869064f, 1.4563469886779785f);
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& p : f.meshes[0].positions) box.extend(p);
  EXPECT_LT((box.min() - lo).cwiseAbs().maxCoeff(), 1e-3f);
  EXPECT_LT((box.max() - hi).cwiseAbs().maxCoeff(), 1e-3f);
  EXPECT_EQ(f.meshes[0].vertex_count(), 511u);
  EXPECT_EQ(f.meshes[0].triangles.size(), 2778u / 3);
  // Its joints live outside the scene (nodes 2 to 20): a second root holds them.
  EXPECT_EQ(f.skeleton.roots().size(), 2u);
}

TEST(GltfSharedData, MatrixNodesBecomeTranslationRotationAndScale) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const GltfFile f = load("skinned/gltf/QuadSkin/quad_skin.glb");
  // "Armature": scale 100, then -90 degrees about x (y -> -z, z -> y).
  const Joint& armature = f.skeleton.joint(*f.skeleton.find("Armature"));
  EXPECT_LT((armature.rest_scale - Eigen::Vector3d(100, 100, 100)).norm(), 1e-9);
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitX()));
  EXPECT_GT(std::abs(armature.rest_rotation.dot(expected)), 1.0 - 1e-9);
}

TEST(GltfSharedData, SkinnedMeshNodesAreNoJoints) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  // robot.glb: 58 nodes, 14 of them only hold the skinned meshes (named like the bones they follow).
  const GltfFile f = load("skinned/gltf/Robot/robot.glb");
  EXPECT_EQ(f.skeleton.joint_count(), 44);
  EXPECT_TRUE(f.skeleton.find("RobotArmature"));
  EXPECT_TRUE(std::none_of(f.warnings.begin(), f.warnings.end(),
                           [](const std::string& w) { return w.find("used twice") != std::string::npos; }));
}

}  // namespace
}  // namespace marionette
