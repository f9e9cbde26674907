// The vertex shader's skinning, read back through transform feedback, against the CPU: reference_skinning (double
// precision, the formulas as written) for a synthetic character with more joints than a 100-matrix uniform
// array holds and with scaled joints, and SkinningJob (what the CPU views draw) for real characters.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/character/builtin.hpp"
#include "marionette/playback/animated_character.hpp"
#include "marionette/render/renderer.hpp"
#include "marionette/skinning/reference_skinning.hpp"
#include "marionette/skinning/synthetic_skin.hpp"
#include "render_test_support.hpp"

namespace marionette {
namespace {

// A random tree of `joints` joints; every fifth has a non-uniform rest scale, so that its children's model
// transforms shear and the dual quaternion path has to split off their stretch.
Character synthetic_character(int joints, std::size_t vertices, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Character c;
  c.source = "synthetic";
  for (int j = 0; j < joints; ++j) {
    Joint joint;
    joint.name = "j" + std::to_string(j);
    joint.parent = j == 0 ? -1 : std::uniform_int_distribution<int>(std::max(0, j - 4), j - 1)(rng);
    joint.offset = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.3;
    joint.rest_rotation = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng))).normalized();
    if (j % 5 == 4) joint.rest_scale = Eigen::Vector3d(1.0 + 0.3 * u(rng), 1.0 + 0.3 * u(rng), 1.0 + 0.3 * u(rng));
    c.skeleton.add_joint(joint);
  }
  c.meshes.push_back(synthetic_skinned_mesh(vertices, joints, 4, seed));
  return c;
}

struct Errors {
  double position = 0.0;  // the largest distance, relative to the mesh's size
  double normal = 0.0;    // the largest distance between unit normals
};

Errors compare(const std::vector<float>& gpu, std::span<const Eigen::Vector3d> positions,
               std::span<const Eigen::Vector3d> normals) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : positions) box.extend(p);
  const double size = box.sizes().maxCoeff();
  Errors e;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const Eigen::Vector3d p(gpu[6 * v], gpu[6 * v + 1], gpu[6 * v + 2]);
    const Eigen::Vector3d n(gpu[6 * v + 3], gpu[6 * v + 4], gpu[6 * v + 5]);
    e.position = std::max(e.position, (p - positions[v]).norm() / size);
    e.normal = std::max(e.normal, (n - normals[v]).norm());
  }
  return e;
}

std::vector<Eigen::Vector3d> widen(std::span<const Eigen::Vector3f> v) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3f& x : v) out.push_back(x.cast<double>());
  return out;
}

// The GPU against the CPU module's SkinningJob, for every mesh of `character` as it is posed.
void expect_gpu_matches_cpu(AnimatedCharacter& character, Renderer& renderer, const std::string& what) {
  for (SkinningMethod method : {SkinningMethod::Linear, SkinningMethod::DualQuaternion}) {
    character.skin_on_cpu(method);
    for (std::size_t m = 0; m < character.meshes().size(); ++m) {
      const Errors e = compare(renderer.capture_gpu_skinning(character, m, method), widen(character.cpu_positions(m)),
                               widen(character.cpu_normals(m)));
      const char* name = method == SkinningMethod::Linear ? "LBS" : "DQS";
      EXPECT_LT(e.position, 1e-4) << what << ", mesh " << m << ", " << name;
      EXPECT_LT(e.normal, 1e-3) << what << ", mesh " << m << ", " << name;
    }
  }
}

TEST(GpuSkinning, MatchesTheReferenceForThreeHundredScaledJoints) {
  MARIONETTE_REQUIRE_GL();
  AnimatedCharacter character(synthetic_character(300, 5000, 7));
  Renderer renderer;
  renderer.set_character(character);
  character.update({});
  const SkinnedMesh& mesh = character.meshes()[0];
  std::vector<Eigen::Vector3d> positions(mesh.vertex_count()), normals(mesh.vertex_count());
  for (SkinningMethod method : {SkinningMethod::Linear, SkinningMethod::DualQuaternion}) {
    reference_skinning(method, mesh, character.skinning_matrices(0), positions, normals);
    const Errors e = compare(renderer.capture_gpu_skinning(character, 0, method), positions, normals);
    EXPECT_LT(e.position, 1e-4) << (method == SkinningMethod::Linear ? "LBS" : "DQS");
    EXPECT_LT(e.normal, 1e-3) << (method == SkinningMethod::Linear ? "LBS" : "DQS");
  }
}

TEST(GpuSkinning, MatchesSkinningJobOnTheBuiltInCharacterWithAnEditedJoint) {
  MARIONETTE_REQUIRE_GL();
  AnimatedCharacter character(builtin_character());
  ASSERT_FALSE(character.meshes().empty()) << "the built-in character has no skin";
  Renderer renderer;
  renderer.set_character(character);
  JointOverrides overrides;
  overrides[*character.skeleton().find("LeftForeArm")] = Eigen::Vector3d(40.0, 70.0, -20.0);
  for (double time : {0.0, 0.45, 1.7}) {
    character.update({0, time, WrapMode::Loop, false, &overrides});
    expect_gpu_matches_cpu(character, renderer, "builtin at " + std::to_string(time) + " s");
  }
}

TEST(GpuSkinning, MatchesSkinningJobOnGltfCharacters) {
  MARIONETTE_REQUIRE_GL();
  MARIONETTE_REQUIRE_SHARED_DATA();
  for (const char* file :
       {"skinned/gltf/CesiumMan/cesium_man.gltf", "skinned/gltf/BrainStem/BrainStem.glb", "skinned/gltf/Fox/Fox.glb"}) {
    AnimatedCharacter character(load_character(testing::shared_data(file).string()));
    Renderer renderer;
    renderer.set_character(character);
    for (double time : {0.0, 0.8}) {
      character.update({0, time, WrapMode::Loop, false, nullptr});
      expect_gpu_matches_cpu(character, renderer, std::string(file) + " at " + std::to_string(time) + " s");
    }
  }
}

}  // namespace
}  // namespace marionette
