#include "marionette/math/transform.hpp"
#include "marionette/skinning/skinning_job.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/platform/simd_target.hpp"
#include "marionette/skinning/dual_quaternion.hpp"
#include "marionette/skinning/synthetic_skin.hpp"
#include "skinning_fixtures.hpp"

namespace marionette {
namespace {

TEST(SkinningMatricesJob, ComposesTheModelTransformWithTheInverseBind) {
  const std::vector<Transform> model = testing::moderate_pose(5, 1, 3.0);
  const std::vector<Transform> inverse_bind = testing::stretched_pose(5, 2);
  std::vector<Transform> out(5);
  ASSERT_TRUE((SkinningMatricesJob{model, inverse_bind, out}.run()));
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(out[i].isApprox(model[i] * inverse_bind[i], 1e-15));
  EXPECT_FALSE((SkinningMatricesJob{model, std::span(inverse_bind).first(4), out}.run()));
  EXPECT_FALSE((SkinningMatricesJob{model, inverse_bind, std::span(out).first(4)}.validate()));
}

TEST(SkinningJob, ValidatesItsBuffers) {
  const PackedSkin skin(synthetic_skinned_mesh(10, 4, 2, 3));
  const std::vector<Transform> matrices(4, Transform::Identity());
  std::vector<Eigen::Vector3f> positions(10), normals(10);
  const SkinningJob good{SkinningMethod::Linear, matrices, &skin, positions, normals, 2};
  EXPECT_TRUE(good.validate());
  SkinningJob job = good;
  job.skin = nullptr;
  EXPECT_FALSE(job.run());
  job = good;
  job.matrices = std::span(matrices).first(3);
  EXPECT_FALSE(job.validate());
  job = good;
  job.positions = std::span(positions).first(9);
  EXPECT_FALSE(job.validate());
  job = good;
  job.normals = {};
  EXPECT_FALSE(job.validate());
  job = good;
  job.threads = 0;
  EXPECT_FALSE(job.validate());
}

TEST(PackedSkin, RejectsAMeshThatValidationWouldReject) {
  SkinnedMesh mesh = synthetic_skinned_mesh(10, 4, 2, 4);
  mesh.joints[7] = 4;  // past the 4 joints: the jobs would read past the palette
  EXPECT_THROW(PackedSkin{mesh}, std::invalid_argument);
  mesh = synthetic_skinned_mesh(10, 4, 2, 4);
  mesh.normals.clear();
  EXPECT_THROW(PackedSkin{mesh}, std::invalid_argument);
}

TEST(PackedSkin, NamesEachVertexsJointPairsOnceEach) {
  const SkinnedMesh mesh = synthetic_skinned_mesh(37, 6, 3, 5);  // 3 blocks, the last one padded
  const PackedSkin skin(mesh);
  const auto& pairs = skin.joint_pairs();
  for (std::size_t a = 0; a < pairs.size(); ++a)
    for (std::size_t b = a + 1; b < pairs.size(); ++b) EXPECT_NE(pairs[a], pairs[b]);
  for (std::size_t block = 0; block < skin.block_count(); ++block)
    for (std::size_t lane = 0; lane < PackedSkin::kBlock; ++lane) {
      const std::size_t v = block * PackedSkin::kBlock + lane;
      for (int k = 1; k < 3; ++k) {
        const std::array<std::uint16_t, 2> expected =
            v < mesh.vertex_count() ? std::array<std::uint16_t, 2>{mesh.vertex_joints(v)[0], mesh.vertex_joints(v)[k]}
                                    : std::array<std::uint16_t, 2>{0, 0};  // padding: joint 0 throughout
        ASSERT_LT(skin.pairs(block)[k - 1][lane], pairs.size());
        EXPECT_EQ(pairs[skin.pairs(block)[k - 1][lane]], expected) << "vertex " << v << ", influence " << k;
      }
    }
}

struct Case {
  std::string name;
  SkinningMethod method;
  bool stretched;  // scale and shear in the joints (the two-phase dual quaternion path)
};

// Every SIMD target this CPU runs (the scalar baseline, SSE4, AVX2, AVX-512 on a recent x86), every
// influence count, vertex counts that leave partial SIMD groups and blocks, one thread and two (20011
// vertices is enough for the job to split the work).
TEST(SkinningJob, MatchesTheReferenceOnEveryTargetInfluenceCountAndThreadCount) {
  const std::vector<Case> cases = {{"linear", SkinningMethod::Linear, false},
                                   {"linear with scale and shear", SkinningMethod::Linear, true},
                                   {"dual quaternion", SkinningMethod::DualQuaternion, false},
                                   {"dual quaternion with scale and shear", SkinningMethod::DualQuaternion, true}};
  constexpr int kJoints = 24;
  for (const Case& c : cases)
    for (int influences = 1; influences <= kMaxInfluences; ++influences)
      for (std::size_t vertices : {1, 13, 37, 597, 20011}) {
        const auto seed = static_cast<std::uint32_t>(vertices * 10 + influences);
        const SkinnedMesh mesh = synthetic_skinned_mesh(vertices, kJoints, influences, seed);
        // Rotations within 45 degrees of each other blend into well-conditioned matrices (see moderate_pose).
        const double angle = kPi / 4;
        const std::vector<Transform> pose =
            c.stretched ? testing::stretched_pose(kJoints, seed, angle) : testing::moderate_pose(kJoints, seed, angle);
        const testing::Skinned expected = testing::skin(testing::Implementation::Reference, c.method, mesh, pose);
        for (const SimdTarget target : supported_simd_targets()) {
          ASSERT_EQ(set_simd_target(target), target);
          for (int threads : {1, 2}) {
            SCOPED_TRACE(::testing::Message() << c.name << ", " << simd_target_name(target) << ", " << influences
                                              << " influences, " << vertices << " vertices, " << threads << " threads");
            const testing::Skinned out = testing::skin(testing::Implementation::Fast, c.method, mesh, pose, threads);
            EXPECT_LT(testing::relative_error(out.positions, expected.positions), 1e-5);
            EXPECT_LT(testing::relative_error(out.normals, expected.normals), 1e-5);
          }
        }
        set_simd_target(SimdTarget::Avx512);
      }
}

// Rotations of up to 180 degrees: many of a vertex's joints lie in the other hemisphere from its first one,
// so the blend takes the short arc only when each such pair's quaternion is negated, on every target.
TEST(SkinningJob, DualQuaternionsTakeTheShortArcOnEveryTarget) {
  constexpr int kJoints = 24;
  for (int influences : {2, 3, 4, 8, 12}) {
    const auto seed = static_cast<std::uint32_t>(100 + influences);
    const SkinnedMesh mesh = synthetic_skinned_mesh(597, kJoints, influences, seed);
    const std::vector<Transform> pose = testing::moderate_pose(kJoints, seed, kPi);
    std::size_t opposed = 0;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
      for (int k = 1; k < influences; ++k)
        opposed += rigid_and_stretch(pose[mesh.vertex_joints(v)[k]])
                       .rigid.real.dot(rigid_and_stretch(pose[mesh.vertex_joints(v)[0]]).rigid.real) < 0.0;
    ASSERT_GT(opposed, mesh.vertex_count() / 4) << "the pose should oppose many pairs";
    const testing::Skinned expected =
        testing::skin(testing::Implementation::Reference, SkinningMethod::DualQuaternion, mesh, pose);
    for (const SimdTarget target : supported_simd_targets()) {
      ASSERT_EQ(set_simd_target(target), target);
      SCOPED_TRACE(::testing::Message() << simd_target_name(target) << ", " << influences << " influences");
      const testing::Skinned out =
          testing::skin(testing::Implementation::Fast, SkinningMethod::DualQuaternion, mesh, pose);
      EXPECT_LT(testing::relative_error(out.positions, expected.positions), 1e-5);
      EXPECT_LT(testing::relative_error(out.normals, expected.normals), 1e-5);
    }
    set_simd_target(SimdTarget::Avx512);
  }
}

}  // namespace
}  // namespace marionette
