#include "marionette/pose_prior/pose_features.hpp"

#include <random>

#include <gtest/gtest.h>

#include "marionette/math/transform.hpp"
#include "marionette/retarget/retarget_job.hpp"
#include "pose_prior/prior_fixture.hpp"

namespace marionette {
namespace {

using testing::BuiltinPrior;

TEST(PoseFeatures, AreZeroAtTheReference) {
  const BuiltinPrior b;
  Eigen::VectorXd f;
  pose_features(b.binding, b.reference, f);
  ASSERT_EQ(f.size(), b.layout.dimensions());
  EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-9);
  // Every joint below the hips has features, and the map named the limbs.
  EXPECT_EQ(b.binding.dimensions(), 3 * (b.character.skeleton.joint_count() - 1) + 4);
  int with_role = 0;
  for (const PoseFeatureJoint& j : b.layout.joints) with_role += j.role.has_value();
  EXPECT_GE(with_role, 16);
}

TEST(PoseFeatures, JointsGoToTheirBodyParts) {
  const BuiltinPrior b;
  // A thumb on the left hand and a tail on the hips, neither with a role: the hand's part and the legs'.
  Skeleton s = b.character.skeleton;
  Joint thumb = s.joint(*s.find("LeftHand"));
  thumb.name = "LeftThumb";
  thumb.parent = *s.find("LeftHand");
  s.add_joint(thumb);
  Joint tail = s.joint(*s.find("Spine"));
  tail.name = "Tail";
  tail.parent = *s.find("Hips");
  tail.offset = -tail.offset;
  s.add_joint(tail);
  const Pose reference = rest_pose(s);
  const PoseFeatureLayout layout = make_pose_feature_layout(s, reference, detect_humanoid_map(s, reference).map);
  const auto part = [&](const char* name) {
    for (const PoseFeatureJoint& j : layout.joints)
      if (j.name == name) return j.part;
    ADD_FAILURE() << name;
    return BodyPart::Legs;
  };
  EXPECT_EQ(part("LeftThumb"), BodyPart::LeftArm);
  EXPECT_FALSE(layout.joints.back().role.has_value());
  EXPECT_EQ(part("Tail"), BodyPart::Legs);
  EXPECT_EQ(part("LeftShoulder"), BodyPart::LeftArm);
  EXPECT_EQ(part("RightHand"), BodyPart::RightArm);
  EXPECT_EQ(part("Head"), BodyPart::Torso);
  EXPECT_EQ(part("Spine1"), BodyPart::Torso);
  EXPECT_EQ(part("RightToeBase"), BodyPart::Legs);
  for (int p = 0; p < kBodyPartCount; ++p)
    EXPECT_EQ(parse_body_part(body_part_name(static_cast<BodyPart>(p))), static_cast<BodyPart>(p));
  EXPECT_FALSE(parse_body_part("tail").has_value());
}

TEST(PoseFeatures, IgnoreTheHeading) {
  const BuiltinPrior b;
  std::mt19937 random(3);
  const Pose pose = testing::jitter(b.walk[7], 0.3, random);
  Pose turned = pose;
  turned.rotations[0] = Eigen::Quaterniond(Eigen::AngleAxisd(1.9, Eigen::Vector3d::UnitY())) * pose.rotations[0];
  Eigen::VectorXd f, g;
  pose_features(b.binding, pose, f);
  pose_features(b.binding, turned, g);
  EXPECT_LT((f - g).cwiseAbs().maxCoeff(), 1e-9);
}

// The binding's analytic Jacobian at `pose` against central differences of its features.
void expect_central_differences(const PoseFeatureBinding& binding, const Skeleton& s, const Pose& pose) {
  Eigen::VectorXd f;
  pose_features(binding, pose, f);
  std::vector<FeatureJacobianBlock> blocks;
  pose_feature_jacobian(binding, pose, f, blocks);
  // Dense: rows the features, columns [w_0 .. w_{n-1}, t].
  const int n = s.joint_count();
  Eigen::MatrixXd analytic = Eigen::MatrixXd::Zero(f.size(), 3 * n + 3);
  for (const FeatureJacobianBlock& block : blocks)
    for (std::size_t k = 0; k < block.variable_blocks.size(); ++k)
      analytic.block(block.row, 3 * block.variable_blocks[k], block.rows, 3) =
          block.values.middleCols(static_cast<Eigen::Index>(3 * k), 3);
  constexpr double h = 1e-6;
  for (int v = 0; v < 3 * n + 3; ++v) {
    Eigen::VectorXd plus, minus;
    for (int sign : {1, -1}) {
      Pose probe = pose;
      if (v < 3 * n)
        probe.rotations[static_cast<std::size_t>(v / 3)] =
            Eigen::Quaterniond(Eigen::AngleAxisd(sign * h, Eigen::Vector3d::Unit(v % 3))) *
            pose.rotations[static_cast<std::size_t>(v / 3)];
      else
        probe.translations[0](v - 3 * n) += sign * h;
      pose_features(binding, probe, sign > 0 ? plus : minus);
    }
    const Eigen::VectorXd numeric = (plus - minus) / (2 * h);
    EXPECT_LT((numeric - analytic.col(v)).cwiseAbs().maxCoeff(), 1e-5) << "variable " << v;
  }
}

TEST(PoseFeatures, JacobianMatchesCentralDifferences) {
  const BuiltinPrior b;
  std::mt19937 random(5);
  expect_central_differences(b.binding, b.character.skeleton, testing::jitter(b.walk[3], 0.5, random));
}

TEST(PoseFeatures, BindToAnotherRigByRole) {
  const BuiltinPrior b;
  // The same body with other joint names: found through the humanoid map, the features agree.
  Skeleton renamed;
  for (int j = 0; j < b.character.skeleton.joint_count(); ++j) {
    Joint joint = b.character.skeleton.joint(j);
    joint.name = "bone" + std::to_string(j);
    renamed.add_joint(joint);
  }
  const HumanoidMap renamed_map = detect_humanoid_map(renamed, b.reference).map;
  const PoseFeatureBinding other = bind_pose_features(b.layout, renamed, b.reference, &renamed_map);
  ASSERT_EQ(other.hips, b.binding.hips);
  std::mt19937 random(7);
  const Pose pose = testing::jitter(b.walk[11], 0.4, random);
  Eigen::VectorXd f, g;
  pose_features(b.binding, pose, f);
  pose_features(other, pose, g);
  // Joints without a role are left out on the other rig; those with one agree.
  ASSERT_LE(g.size(), f.size());
  ASSERT_GE(g.size(), 3 * 16 + 4);
  for (Eigen::Index i = 0; i < g.size(); ++i) EXPECT_NEAR(g(i), f(other.present[static_cast<std::size_t>(i)]), 1e-9);
}

// The built-in body as another rig: joints renamed, arms 40 degrees down in its rest pose, facing +x, and
// every joint's frame turned by a twist of its own (rest rotation T_parent^-1 T_j, offsets T_parent^-1 offset).
Skeleton another_rig(const Skeleton& builtin) {
  const Eigen::Quaterniond facing(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()));
  const auto twist = [](int j) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * j + 0.2, Eigen::Vector3d(1, 2, 3).normalized()));
  };
  Skeleton out;
  for (int j = 0; j < builtin.joint_count(); ++j) {
    Joint joint = builtin.joint(j);
    Eigen::Quaterniond rest = joint.rest_rotation;
    if (joint.name == "LeftArm") rest = Eigen::AngleAxisd(-40.0 * kDegreesToRadians, Eigen::Vector3d::UnitZ()) * rest;
    if (joint.name == "RightArm") rest = Eigen::AngleAxisd(40.0 * kDegreesToRadians, Eigen::Vector3d::UnitZ()) * rest;
    if (joint.parent < 0) {
      joint.rest_rotation = facing * rest * twist(j);
      joint.offset = facing * joint.offset;
    } else {
      joint.rest_rotation = twist(joint.parent).inverse() * rest * twist(j);
      joint.offset = twist(joint.parent).inverse() * joint.offset;
    }
    joint.name = "other_" + joint.name;
    out.add_joint(joint);
  }
  for (EndSite site : builtin.end_sites()) {
    site.offset = twist(site.parent).inverse() * site.offset;
    out.add_end_site(site);
  }
  return out;
}

TEST(PoseFeatures, APoseRetargetedOntoAnotherRigHasTheSameFeatures) {
  const BuiltinPrior b;
  const Skeleton other = another_rig(b.character.skeleton);
  const Pose other_rest = rest_pose(other);
  const HumanoidMap other_map = detect_humanoid_map(other, other_rest).map;
  ASSERT_TRUE(other_map.missing_core_roles().empty());
  const PoseFeatureBinding bound = bind_pose_features(b.layout, other, other_rest, &other_map);
  ASSERT_NE(bound.to_layout_axes.angularDistance(Eigen::Quaterniond::Identity()), 0.0);
  const RetargetRig rig =
      build_retarget_rig({&b.character.skeleton, &b.map, &b.reference}, {&other, &other_map, &other_rest});
  RetargetWorkspace workspace;
  Pose retargeted(other.joint_count());
  std::mt19937 random(3);
  for (int frame : {0, 7, 15, 22}) {
    const Pose pose = testing::jitter(b.walk[static_cast<std::size_t>(frame)], 0.3, random);
    ASSERT_TRUE((RetargetJob{&rig, &pose, {}, &workspace, &retargeted}.run()));
    Eigen::VectorXd f, g;
    pose_features(b.binding, pose, f);
    pose_features(bound, retargeted, g);
    ASSERT_EQ(g.size(), f.size());
    for (Eigen::Index i = 0; i < g.size(); ++i) EXPECT_NEAR(g(i), f(i), 1e-9) << "frame " << frame << ", feature " << i;
  }
  // At its own rest pose, which stands with its arms down, the other rig's arms have turned from the layout's.
  Eigen::VectorXd at_rest;
  pose_features(bound, other_rest, at_rest);
  EXPECT_GT(at_rest.cwiseAbs().maxCoeff(), 0.5);
}

TEST(PoseFeatures, AnotherRigAlignsToTheMeanPoseNotTheReference) {
  // The layout's reference is the rest pose, its mean pose a walking frame: the other rig's rest pose stands
  // for the mean, as retargeting from that frame would have it.
  const BuiltinPrior b;
  const Pose& mean = b.walk[9];
  const PoseFeatureLayout layout = make_pose_feature_layout(b.character.skeleton, b.reference, b.map, &mean);
  const PoseFeatureBinding own = bind_pose_features(layout, b.character.skeleton, b.reference, nullptr);
  const Skeleton other = another_rig(b.character.skeleton);
  const Pose other_rest = rest_pose(other);
  const HumanoidMap other_map = detect_humanoid_map(other, other_rest).map;
  const PoseFeatureBinding bound = bind_pose_features(layout, other, other_rest, &other_map);
  const RetargetRig rig = build_retarget_rig({&b.character.skeleton, &b.map, &mean}, {&other, &other_map, &other_rest});
  RetargetWorkspace workspace;
  Pose retargeted(other.joint_count());
  // The hips' height is the exception: retargeting carries M's hips height onto the rest pose's, the binding
  // measures the rest pose from its lowest leg joint (at M's height). The two differ by one constant, as much
  // as M's lowest leg joint stands higher than the rest pose's (here 5 cm, 0.06 leg lengths).
  const Eigen::Index height = layout.hips_feature(3);
  std::optional<double> height_offset;
  const auto expect_same_features = [&](const Pose& pose, const std::string& what) {
    ASSERT_TRUE((RetargetJob{&rig, &pose, {}, &workspace, &retargeted}.run()));
    Eigen::VectorXd f, g;
    pose_features(own, pose, f);
    pose_features(bound, retargeted, g);
    ASSERT_EQ(g.size(), f.size());
    for (Eigen::Index i = 0; i < height; ++i) EXPECT_NEAR(g(i), f(i), 1e-9) << what << ", feature " << i;
    if (!height_offset) height_offset = g(height) - f(height);
    EXPECT_NEAR(g(height) - f(height), *height_offset, 1e-9) << what;
  };
  std::mt19937 random(13);
  for (int frame : {0, 9, 20})
    expect_same_features(testing::jitter(b.walk[static_cast<std::size_t>(frame)], 0.3, random),
                         "frame " + std::to_string(frame));
  EXPECT_LT(std::abs(*height_offset), 0.1);
  // And M carried over reads as M: the bones' alignment is to it.
  expect_same_features(mean, "the mean pose");
  Eigen::VectorXd of_mean;
  pose_features(own, mean, of_mean);
  // With the reference standing in for M (what a layout made from one pose does), the features differ.
  const PoseFeatureLayout from_reference = make_pose_feature_layout(b.character.skeleton, b.reference, b.map);
  Eigen::VectorXd misaligned;
  pose_features(bind_pose_features(from_reference, other, other_rest, &other_map), retargeted, misaligned);
  EXPECT_GT((misaligned - of_mean).cwiseAbs().maxCoeff(), 0.1);
}

TEST(PoseFeatures, AnotherRigsHeightIsMeasuredFromItsLegsNotItsRestPose) {
  // CMU's rest pose hangs with the hips at the origin and its clips stand on y = 0: the rig's reference is
  // measured from its lowest leg joint, so a pose of it standing on the ground has the layout's height.
  const BuiltinPrior b;
  Skeleton hanging = another_rig(b.character.skeleton);
  const double standing = hanging.joint(0).offset.y();
  Skeleton moved;
  for (Joint joint : hanging.joints()) {
    if (joint.parent < 0) joint.offset.y() = 0.0;
    moved.add_joint(joint);
  }
  for (const EndSite& site : hanging.end_sites()) moved.add_end_site(site);
  const Pose rest = rest_pose(moved);
  const HumanoidMap map = detect_humanoid_map(moved, rest).map;
  const PoseFeatureBinding bound = bind_pose_features(b.layout, moved, rest, &map);
  Pose on_the_ground = rest;
  on_the_ground.translations[0].y() = standing;
  Eigen::VectorXd hung, stands;
  pose_features(bound, rest, hung);
  pose_features(bound, on_the_ground, stands);
  EXPECT_NEAR(stands(stands.size() - 1), 0.0, 1e-9);
  EXPECT_NEAR(hung(hung.size() - 1), -standing / b.layout.leg_length, 1e-9);
}

TEST(PoseFeatures, AFileWithoutAMeanPoseBindsToItsOwnRigOnly) {
  BuiltinPrior b;
  b.layout.alignment.reset();
  EXPECT_NO_THROW(bind_pose_features(b.layout, b.character.skeleton, b.reference, nullptr));
  const Skeleton other = another_rig(b.character.skeleton);
  const Pose other_rest = rest_pose(other);
  const HumanoidMap other_map = detect_humanoid_map(other, other_rest).map;
  EXPECT_THROW(bind_pose_features(b.layout, other, other_rest, &other_map), std::invalid_argument);
}

// The built-in skeleton without Spine1: Spine2 (the chest) hangs from Spine, where Spine1 put it.
Skeleton with_two_spine_joints(const Skeleton& builtin) {
  const int removed = *builtin.find("Spine1");
  const auto index = [&](int j) { return j < removed ? j : j - 1; };
  Skeleton out;
  for (int j = 0; j < builtin.joint_count(); ++j) {
    if (j == removed) continue;
    Joint joint = builtin.joint(j);
    if (joint.parent == removed) {
      joint.offset = builtin.joint(removed).offset + builtin.joint(removed).rest_rotation * joint.offset;
      joint.rest_rotation = builtin.joint(removed).rest_rotation * joint.rest_rotation;
      joint.parent = builtin.joint(removed).parent;
    }
    if (joint.parent >= 0) joint.parent = index(joint.parent);
    out.add_joint(joint);
  }
  for (EndSite site : builtin.end_sites()) {
    site.parent = index(site.parent);
    out.add_end_site(site);
  }
  return out;
}

TEST(PoseFeatures, ALongerSpineIsCoveredWhole) {
  // A prior learned on a rig with two spine joints, bound to the built-in character's three: the layout's
  // first spine joint stands at Spine1 (measured from the hips, through Spine), its chest at Spine2.
  const Character builtin = builtin_character();
  const Skeleton two = with_two_spine_joints(builtin.skeleton);
  const Pose two_rest = rest_pose(two), rest = rest_pose(builtin.skeleton);
  const HumanoidMap two_map = detect_humanoid_map(two, two_rest).map,
                    map = detect_humanoid_map(builtin.skeleton, rest).map;
  ASSERT_EQ(two_map.chain(HumanoidRole::Spine).size(), 2u);
  const PoseFeatureLayout layout = make_pose_feature_layout(two, two_rest, two_map);
  const PoseFeatureBinding own = bind_pose_features(layout, two, two_rest, nullptr);
  const PoseFeatureBinding bound = bind_pose_features(layout, builtin.skeleton, rest, &map);
  for (int j = 1; j < builtin.skeleton.joint_count(); ++j)
    EXPECT_TRUE(bound.covers(j)) << builtin.skeleton.joint(j).name;
  ASSERT_EQ(bound.dimensions(), layout.dimensions());
  const std::size_t spine = 0, chest = 1;
  ASSERT_EQ(layout.joints[chest].name, "Spine2");
  EXPECT_EQ(bound.chains[spine], (std::vector<int>{*builtin.skeleton.find("Spine"), *builtin.skeleton.find("Spine1")}));
  EXPECT_EQ(bound.chains[chest], (std::vector<int>{*builtin.skeleton.find("Spine2")}));

  // Below the chest, a pose carried onto the longer spine by retargeting has the same features.
  const RetargetRig rig = build_retarget_rig({&two, &two_map, &two_rest}, {&builtin.skeleton, &map, &rest});
  RetargetWorkspace workspace;
  Pose retargeted(builtin.skeleton.joint_count());
  std::mt19937 random(11);
  const Pose pose = testing::jitter(rest_pose(two), 0.4, random);
  ASSERT_TRUE((RetargetJob{&rig, &pose, {}, &workspace, &retargeted}.run()));
  Eigen::VectorXd f, g;
  pose_features(own, pose, f);
  pose_features(bound, retargeted, g);
  for (Eigen::Index i = PoseFeatureLayout::joint_feature(chest + 1, 0); i < g.size(); ++i)
    EXPECT_NEAR(g(i), f(i), 1e-9) << "feature " << i;
  expect_central_differences(bound, builtin.skeleton, retargeted);
}

}  // namespace
}  // namespace marionette
