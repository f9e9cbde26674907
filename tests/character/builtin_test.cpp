#include "marionette/character/builtin.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/animation/channel_animation.hpp"
#include "marionette/animation/sampling.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/playback/animated_character.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skeleton/normalization.hpp"
#include "marionette/skinning/reference_skinning.hpp"

namespace marionette {
namespace {

struct Posed {
  std::vector<Transform> joints;
  std::vector<Eigen::Vector3d> tips;
};

Posed pose_at(const Character& c, const ChannelAnimation& a, double time) {
  Pose pose(c.skeleton.joint_count());
  ChannelSamplingJob{&a, time, WrapMode::Loop, &pose}.run();
  Posed out{std::vector<Transform>(c.skeleton.joint_count()),
            std::vector<Eigen::Vector3d>(c.skeleton.end_sites().size())};
  LocalToModelJob{&c.skeleton, &pose, Transform::Identity(), out.joints}.run();
  end_site_positions(c.skeleton, out.joints, out.tips);
  return out;
}

TEST(Builtin, AHumanoidInCentimetres) {
  const Character c = load_character("builtin:");
  EXPECT_EQ(c.source, "builtin:");
  EXPECT_GE(c.skeleton.joint_count(), 20);
  EXPECT_LE(c.skeleton.joint_count(), 25);
  for (const char* name : {"Hips", "Head", "LeftHand", "RightHand", "LeftFoot", "RightFoot", "LeftForeArm"})
    EXPECT_TRUE(c.skeleton.find(name)) << name;
  const Pose rest = rest_pose(c.skeleton);
  std::vector<Transform> model(c.skeleton.joint_count());
  LocalToModelJob{&c.skeleton, &rest, Transform::Identity(), model}.run();
  const Eigen::AlignedBox3d box = skeleton_bounds(c.skeleton, model);
  EXPECT_NEAR(box.sizes().y(), 174.0, 5.0);  // 1.75 m
  EXPECT_NEAR(box.min().y(), 0.0, 2.0);
  // Arm span about equals height, as in people.
  EXPECT_NEAR(box.sizes().x(), 178.0, 10.0);
}

TEST(Builtin, WalkLoopsSeamlesslyAndMovesTheFeet) {
  const Character c = builtin_character();
  ASSERT_EQ(c.clips.size(), 1u);
  ASSERT_NE(c.clips[0].channels(), nullptr);
  const ChannelClip& walk = *c.clips[0].channels();
  EXPECT_GE(walk.duration(), 2.0);
  EXPECT_LE(walk.duration(), 5.0);
  const auto first = walk.frame(0), last = walk.frame(walk.frame_count - 1);
  for (int i = 0; i < walk.channel_count(); ++i) EXPECT_NEAR(first[i], last[i], 1e-9);

  const ChannelAnimation a = ChannelAnimationBuilder{}(c.skeleton, walk);
  const int left_foot = *c.skeleton.find("LeftFoot");
  double min_z = 1e9, max_z = -1e9, lowest_tip = 1e9;
  for (int f = 0; f < 60; ++f) {
    const Posed p = pose_at(c, a, f * walk.duration() / 60);
    min_z = std::min(min_z, p.joints[left_foot].translation().z());
    max_z = std::max(max_z, p.joints[left_foot].translation().z());
    for (const auto& tip : p.tips) lowest_tip = std::min(lowest_tip, tip.y());
  }
  EXPECT_GT(max_z - min_z, 30.0);  // a stride of several tens of centimetres
  EXPECT_GT(lowest_tip, -5.0);     // feet do not sink far into the ground
  EXPECT_LT(lowest_tip, 8.0);      // and do reach it
}

TEST(Character, UnknownKindsAreBadInput) {
  EXPECT_THROW(load_character("walk.xyz"), InputError);
  EXPECT_THROW(load_character("/no/such/file.bvh"), InputError);
}

}  // namespace
}  // namespace marionette

namespace marionette {
namespace {

// Every edge of a closed surface is shared by exactly two triangles.
bool closed(const SkinnedMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) ++edges[std::minmax(t[e], t[(e + 1) % 3])];
  return std::all_of(edges.begin(), edges.end(), [](const auto& e) { return e.second == 2; });
}

double volume(const SkinnedMesh& mesh, const std::vector<Eigen::Vector3d>& p) {
  double v = 0.0;
  for (const auto& t : mesh.triangles) v += p[t[0]].dot(p[t[1]].cross(p[t[2]])) / 6.0;
  return v;
}

TEST(BuiltinSkin, SmoothClosedAndWeighted) {
  const Character c = builtin_character();
  ASSERT_EQ(c.meshes.size(), 1u);
  SkinnedMesh mesh = c.meshes[0];
  EXPECT_GE(mesh.triangles.size(), 20000u);
  EXPECT_TRUE(closed(mesh));
  std::vector<std::string> warnings;
  ASSERT_EQ(validate_skinned_mesh(mesh, warnings), std::nullopt);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  for (const auto& n : mesh.normals) ASSERT_NEAR(n.norm(), 1.0f, 1e-5f);
  // Outward: the enclosed volume is positive, and about a person's (65 litres = 65 000 cm^3, give or take).
  std::vector<Eigen::Vector3d> rest(mesh.positions.size());
  for (std::size_t v = 0; v < rest.size(); ++v) rest[v] = mesh.positions[v].cast<double>();
  EXPECT_GT(volume(mesh, rest), 30000.0);
  EXPECT_LT(volume(mesh, rest), 120000.0);
}

// Over the walk, with both methods: no edge stretches or shrinks far, and the volume holds.
TEST(BuiltinSkin, WalkDeformsWellWithLbsAndDqs) {
  AnimatedCharacter walker(builtin_character());
  const SkinnedMesh& mesh = walker.meshes()[0];
  std::vector<Eigen::Vector3d> rest(mesh.positions.size()), p(rest.size()), n(rest.size());
  for (std::size_t v = 0; v < rest.size(); ++v) rest[v] = mesh.positions[v].cast<double>();
  const double rest_volume = volume(mesh, rest);
  for (SkinningMethod method : {SkinningMethod::Linear, SkinningMethod::DualQuaternion}) {
    std::vector<double> ratios;
    double worst_volume = 0.0;
    for (int i = 0; i < 12; ++i) {
      walker.update({0, i * walker.clip_duration(0) / 12, WrapMode::Loop});
      reference_skinning(method, mesh, walker.skinning_matrices(0), p, n);
      for (const auto& t : mesh.triangles)
        for (int e = 0; e < 3; ++e) {
          const double rest_length = (rest[t[e]] - rest[t[(e + 1) % 3]]).norm();
          if (rest_length < 0.3) continue;  // a quarter of the grid cell: tiny edges' ratios say nothing
          ratios.push_back((p[t[e]] - p[t[(e + 1) % 3]]).norm() / rest_length);
        }
      worst_volume = std::max(worst_volume, std::abs(volume(mesh, p) / rest_volume - 1.0));
    }
    std::sort(ratios.begin(), ratios.end());
    const auto at = [&](double q) {
      return ratios[static_cast<std::size_t>(q * static_cast<double>(ratios.size() - 1))];
    };
    std::printf("method %d: edge length ratios min %.3f, 1%% %.3f, 50%% %.3f, 99%% %.3f, max %.3f; volume %.2f%%\n",
                static_cast<int>(method), at(0), at(0.01), at(0.5), at(0.99), at(1), 100 * worst_volume);
    // The arms hang 72 degrees below the T-pose they were bound in, so the armpits fold: a few edges there
    // shrink or stretch a lot, as in any linear or dual quaternion rig; almost all stay near their length.
    EXPECT_GT(at(0.01), 0.5) << static_cast<int>(method);
    EXPECT_LT(at(0.99), 1.6) << static_cast<int>(method);
    EXPECT_NEAR(at(0.5), 1.0, 0.05) << static_cast<int>(method);
    EXPECT_LT(at(1), 5.0) << static_cast<int>(method);
    EXPECT_LT(worst_volume, 0.03) << static_cast<int>(method);
  }
}

}  // namespace
}  // namespace marionette
