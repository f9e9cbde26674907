// detect_humanoid_map on the rigs of ../shared/data and on the built-in character renamed, mirrored and
// stripped of names: the map comes from topology and the rest pose, names only hint.
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/character/builtin.hpp"
#include "marionette/retarget/humanoid_map.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "rigs.hpp"

namespace marionette {
namespace {

using R = HumanoidRole;

std::string joint_name(const Skeleton& s, const HumanoidMap& map, HumanoidRole role) {
  const int j = map.joint(role);
  return j < 0 ? "-" : s.joint(j).name;
}

HumanoidDetection detect(const Character& c) {
  return find_humanoid_reference(c.skeleton, c.clips.empty() ? nullptr : &c.clips.front(), std::nullopt).detection;
}

// The same skeleton with each joint renamed by `rename`.
Skeleton renamed(const Skeleton& s, const auto& rename) {
  Skeleton out;
  for (int j = 0; j < s.joint_count(); ++j) {
    Joint joint = s.joint(j);
    joint.name = rename(j, joint.name);
    out.add_joint(joint);
  }
  for (const EndSite& site : s.end_sites()) out.add_end_site(site);
  return out;
}

TEST(HumanoidRoles, NamesRoundTripAndSidesMirror) {
  for (int r = 0; r < kHumanoidRoleCount; ++r)
    EXPECT_EQ(parse_humanoid_role(humanoid_role_name(static_cast<R>(r))), static_cast<R>(r));
  EXPECT_FALSE(parse_humanoid_role("tail"));
  EXPECT_EQ(sided(R::LeftForearm, BodySide::Right), R::RightForearm);
  EXPECT_EQ(sided(R::LeftToes, BodySide::Right), R::RightToes);
  EXPECT_EQ(sided(R::LeftShoulder, BodySide::Left), R::LeftShoulder);
}

TEST(HumanoidNames, TheSideEachConventionWrites) {
  for (const char* left : {"LeftArm", "mixamorig:LeftHand", "LHipJoint", "thigh_l", "Arm.L", "l_thigh", "hand_L"})
    EXPECT_EQ(name_side(left), BodySide::Left) << left;
  for (const char* right : {"RightUpLeg", "RThumb", "calf_r", "Hand.R", "Shoulder_R"})
    EXPECT_EQ(name_side(right), BodySide::Right) << right;
  for (const char* none : {"Hips", "LowerBack", "Leg", "Ring2", "Spine1", "lowerarm", "root"})
    EXPECT_FALSE(name_side(none)) << none;
}

TEST(HumanoidDetection, TheBuiltInCharacterFillsEveryRole) {
  const Character c = builtin_character();
  const HumanoidDetection found = detect(c);
  const auto name = [&](R role) { return joint_name(c.skeleton, found.map, role); };
  EXPECT_EQ(name(R::Hips), "Hips");
  EXPECT_EQ(found.map.chain(R::Spine).size(), 3u);
  EXPECT_EQ(name(R::Spine), "Spine2");
  EXPECT_EQ(name(R::Neck), "Neck");
  EXPECT_EQ(name(R::Head), "Head");
  EXPECT_EQ(name(R::LeftShoulder), "LeftShoulder");
  EXPECT_EQ(name(R::LeftUpperArm), "LeftArm");
  EXPECT_EQ(name(R::RightForearm), "RightForeArm");
  EXPECT_EQ(name(R::RightHand), "RightHand");
  EXPECT_EQ(name(R::LeftUpperLeg), "LeftUpLeg");
  EXPECT_EQ(name(R::RightLowerLeg), "RightLeg");
  EXPECT_EQ(name(R::LeftFoot), "LeftFoot");
  EXPECT_EQ(name(R::RightToes), "RightToeBase");
  for (int r = 0; r < kHumanoidRoleCount; ++r)
    EXPECT_FALSE(found.map.roles[r].empty()) << humanoid_role_name(static_cast<R>(r));
  EXPECT_EQ(validate_humanoid_map(c.skeleton, found.map), "");
  EXPECT_TRUE(found.notes.empty());
}

TEST(HumanoidDetection, WithoutNamesTheSameJointsPlayTheSameRoles) {
  const Skeleton named = builtin_character().skeleton;
  const Skeleton anonymous = renamed(named, [](int j, const std::string&) { return "joint" + std::to_string(j); });
  const HumanoidMap a = detect_humanoid_map(named, rest_pose(named)).map;
  const HumanoidMap b = detect_humanoid_map(anonymous, rest_pose(anonymous)).map;
  EXPECT_EQ(a.roles, b.roles);
}

TEST(HumanoidDetection, TheRestPoseDecidesTheSideOverNames) {
  // Left and Right swapped in every name: the joints on the body's left (+x, the toes point +z) stay left.
  const Skeleton named = builtin_character().skeleton;
  const Skeleton mirrored = renamed(named, [](int, std::string name) {
    if (name.starts_with("Left")) return "Right" + name.substr(4);
    if (name.starts_with("Right")) return "Left" + name.substr(5);
    return name;
  });
  const HumanoidDetection found = detect_humanoid_map(mirrored, rest_pose(mirrored));
  EXPECT_EQ(joint_name(mirrored, found.map, R::LeftUpperLeg), "RightUpLeg");
  EXPECT_EQ(joint_name(mirrored, found.map, R::LeftHand), "RightHand");
  ASSERT_FALSE(found.notes.empty());
  EXPECT_NE(found.notes.front().find("the pose decides"), std::string::npos) << found.notes.front();
}

struct RigCase {
  const char* path;
  const char* left_upper_arm;  // "" where the rig has no names to check
  const char* left_upper_leg;
};

class HumanoidRig : public ::testing::TestWithParam<RigCase> {};

TEST_P(HumanoidRig, MapsEveryCoreRoleWithLeftOnTheLeft) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const Character& c = testing::rig(GetParam().path);
  const HumanoidDetection found = detect(c);
  EXPECT_TRUE(found.map.missing_core_roles().empty());
  EXPECT_EQ(validate_humanoid_map(c.skeleton, found.map), "");
  if (*GetParam().left_upper_arm) {
    EXPECT_EQ(joint_name(c.skeleton, found.map, R::LeftUpperArm), GetParam().left_upper_arm);
  }
  if (*GetParam().left_upper_leg) {
    EXPECT_EQ(joint_name(c.skeleton, found.map, R::LeftUpperLeg), GetParam().left_upper_leg);
  }
  // Left legs and arms on one side, right ones on the other, in the reference pose.
  const HumanoidReference reference =
      find_humanoid_reference(c.skeleton, c.clips.empty() ? nullptr : &c.clips.front(), std::nullopt);
  std::vector<Transform> model(static_cast<std::size_t>(c.skeleton.joint_count()));
  const LocalToModelJob fk{&c.skeleton, &reference.pose, Transform::Identity(), model};
  ASSERT_TRUE(fk.run());
  const auto at = [&](R role) { return model[found.map.joint(role)].translation(); };
  const Eigen::Vector3d left = at(R::LeftUpperLeg) - at(R::RightUpperLeg);
  for (R role : {R::LeftUpperArm, R::LeftHand, R::LeftLowerLeg}) {
    const R right = static_cast<R>(static_cast<int>(role) + 4);
    if (found.map.has(role) && found.map.has(right)) {
      EXPECT_GT((at(role) - at(right)).dot(left), 0.0) << humanoid_role_name(role);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SharedData, HumanoidRig,
                         ::testing::Values(RigCase{"bvh/cmu/01_01.bvh", "LeftArm", "LeftUpLeg"},
                                           RigCase{testing::kBandaiWalk, "UpperArm_L", "UpperLeg_L"},
                                           RigCase{"bvh/misc/mixamo_test_freebvh.bvh", "mixamorig:LeftArm",
                                                   "mixamorig:LeftUpLeg"},
                                           RigCase{"bvh/lafan1/Geno_bind.bvh", "LeftArm", "LeftUpLeg"},
                                           RigCase{"skinned/other/Geno/Geno.fbx", "LeftArm", "LeftUpLeg"},
                                           RigCase{"skinned/gltf/CesiumMan/cesium_man.gltf", "", ""},
                                           RigCase{"skinned/gltf/RiggedFigure/RiggedFigure.glb", "", ""},
                                           RigCase{"skinned/gltf/Robot/robot.glb", "UpperArm.L", "UpperLeg.L"},
                                           RigCase{"skinned/gltf/BrainStem/BrainStem.glb", "", ""}),
                         [](const ::testing::TestParamInfo<RigCase>& rig_case) {
                           std::string name = std::filesystem::path(rig_case.param.path).stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(HumanoidDetection, QuadrupedsAndLooseBonesAreRefusedWithTheMissingRoles) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  for (const char* path : {"skinned/gltf/Fox/Fox.glb", "skinned/gltf/QuadSkin/quad_skin.glb"}) {
    const HumanoidDetection found = detect(testing::rig(path));
    const std::vector<R> missing = found.map.missing_core_roles();
    EXPECT_NE(std::ranges::find(missing, R::LeftUpperLeg), missing.end()) << path;
    EXPECT_NE(std::ranges::find(missing, R::RightLowerLeg), missing.end()) << path;
    EXPECT_FALSE(found.notes.empty()) << path;
  }
}

}  // namespace
}  // namespace marionette
