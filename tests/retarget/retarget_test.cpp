// Retargeting on the pairs of the issue, measured: every mapped bone's world direction against the source's,
// the hips' speed in leg lengths a second, the feet's sliding while the source's are in contact and the
// contact frames; and exactly on the built-in character onto itself.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/character/builtin.hpp"
#include "marionette/io/humanoid_map_file.hpp"
#include "marionette/retarget/retarget_clip.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "rigs.hpp"

namespace marionette {
namespace {

using R = HumanoidRole;

struct Mapped {
  HumanoidReference reference;
  HumanoidMap map;
};

Mapped mapped(const Character& c, const std::string& map_file) {
  Mapped m{find_humanoid_reference(c.skeleton, c.clips.empty() ? nullptr : &c.clips.front(), std::nullopt), {}};
  m.map = map_file.empty() ? m.reference.detection.map : read_humanoid_map(c.skeleton, map_file);
  return m;
}

std::vector<Transform> model_of(const Skeleton& s, const Pose& pose) {
  std::vector<Transform> model(static_cast<std::size_t>(s.joint_count()));
  LocalToModelJob{&s, &pose, Transform::Identity(), model}.run();
  return model;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

Eigen::Vector3d horizontal(const Eigen::Vector3d& v, const Eigen::Vector3d& up) { return v - v.dot(up) * up; }

// A source clip on a target, with both sides' joints at every frame.
struct RetargetRun {
  Mapped from, to;
  RetargetRig rig;
  RetargetedFrames frames;
  double fps = 30.0;
  std::vector<std::vector<Transform>> source, target;

  RetargetRun(const Character& source_character, const Character& target_character, const std::string& target_map)
      : from(mapped(source_character, "")), to(mapped(target_character, target_map)) {
    rig = build_retarget_rig({&source_character.skeleton, &from.map, &from.reference.pose, source_character.layout()},
                             {&target_character.skeleton, &to.map, &to.reference.pose, target_character.layout()});
    const Clip& clip = source_character.clips.front();
    fps = clip.channels() ? 1.0 / clip.channels()->frame_time : 30.0;
    frames = retarget_clip(rig, clip, {.fps = fps});
    const ClipPlayer player(source_character.skeleton, clip);
    Pose pose(source_character.skeleton.joint_count());
    for (const PoseKey& key : frames.keys.keys) {
      player.sample(key.time, WrapMode::Clamp, pose);
      source.push_back(model_of(source_character.skeleton, pose));
      target.push_back(model_of(target_character.skeleton, key.pose));
    }
  }
};

struct PairCase {
  const char* source;
  const char* target;
  const char* target_map = "";  // a preset in tests/data/retarget, for a target the detection refuses
};

class RetargetPair : public ::testing::TestWithParam<PairCase> {
 protected:
  void SetUp() override {
    MARIONETTE_REQUIRE_SHARED_DATA();
    const std::string map = *GetParam().target_map ? testing::test_data(GetParam().target_map).string() : "";
    run_.emplace(testing::rig(GetParam().source), testing::rig(GetParam().target), map);
  }
  std::optional<RetargetRun> run_;
};

TEST_P(RetargetPair, EveryMappedBonePointsWhereTheSourcesDoes) {
  const RetargetRun& r = *run_;
  const Eigen::Quaterniond target_to_source = r.rig.target_from_source.inverse();
  // Each bone from a role to the next one along the body, where both maps have both, and across the hips and
  // shoulders (which way the body faces).
  std::vector<std::pair<R, R>> bones = {
      {R::Spine, R::Head}, {R::RightUpperLeg, R::LeftUpperLeg}, {R::RightUpperArm, R::LeftUpperArm}};
  for (BodySide side : {BodySide::Left, BodySide::Right})
    for (auto [from, to] : {std::pair{R::LeftUpperArm, R::LeftForearm},
                            {R::LeftForearm, R::LeftHand},
                            {R::LeftUpperLeg, R::LeftLowerLeg},
                            {R::LeftLowerLeg, R::LeftFoot},
                            {R::LeftFoot, R::LeftToes}})
      bones.emplace_back(sided(from, side), sided(to, side));
  int measured = 0;
  double worst = 0.0;
  for (auto [from, to] : bones) {
    if (!r.from.map.has(from) || !r.from.map.has(to) || !r.to.map.has(from) || !r.to.map.has(to)) continue;
    const auto length = [&](const std::vector<Transform>& model, const HumanoidMap& map) {
      return (model[map.joint(to)].translation() - model[map.joint(from)].translation()).norm();
    };
    if (length(r.target.front(), r.to.map) == 0.0 || length(r.source.front(), r.from.map) == 0.0)
      continue;  // Greenman's hips
    std::vector<double> degrees;
    for (std::size_t f = 0; f < r.source.size(); ++f) {
      const auto direction = [&](const std::vector<Transform>& model, const HumanoidMap& map) {
        return (model[map.joint(to)].translation() - model[map.joint(from)].translation()).normalized();
      };
      const double cosine =
          (target_to_source * direction(r.target[f], r.to.map)).dot(direction(r.source[f], r.from.map));
      degrees.push_back(std::acos(std::clamp(cosine, -1.0, 1.0)) / kDegreesToRadians);
    }
    EXPECT_LE(median(degrees), 10.0) << humanoid_role_name(from) << " to " << humanoid_role_name(to);
    worst = std::max(worst, median(degrees));
    ++measured;
  }
  std::printf("figure: %d bones, the worst median angle to the source's %.2f degrees\n", measured, worst);
  EXPECT_GE(measured, 3);
}

TEST_P(RetargetPair, TheHipsMoveAsFastInLegLengths) {
  const RetargetRun& r = *run_;
  const auto speed = [&](const std::vector<std::vector<Transform>>& frames, int hips, const Eigen::Vector3d& up,
                         double leg) {
    double path = 0.0;
    for (std::size_t f = 1; f < frames.size(); ++f)
      path += horizontal(frames[f][hips].translation() - frames[f - 1][hips].translation(), up).norm();
    return path * r.fps / static_cast<double>(std::max<std::size_t>(frames.size() - 1, 1)) / leg;
  };
  const double source = speed(r.source, r.rig.source_hips, r.rig.source_up, r.rig.source_leg_length);
  const double target = speed(r.target, r.rig.target_hips, r.rig.target_up, r.rig.target_leg_length);
  EXPECT_NEAR(target, source, 0.05 * source) << "leg lengths a second";
  std::printf("figure: hips %.4f leg lengths/s, source %.4f\n", target, source);
}

TEST_P(RetargetPair, PlantedFeetSlideNoMoreThanTheSourcesAndTouchDownTogether) {
  const RetargetRun& r = *run_;
  for (int side = 0; side < 2; ++side) {
    const int source_foot = r.rig.source_feet[side], target_foot = r.rig.target_feet[side];
    if (source_foot < 0 || target_foot < 0) continue;
    const std::vector<char>& contact = r.frames.contacts[side];
    // Horizontal foot speed in leg lengths a second, over the frames in contact with the one before.
    double source_slide = 0.0, target_slide = 0.0;
    int frames = 0;
    for (std::size_t f = 1; f < contact.size(); ++f) {
      if (!contact[f] || !contact[f - 1]) continue;
      const auto slide = [&](const std::vector<std::vector<Transform>>& model, int foot, const Eigen::Vector3d& up,
                             double leg) {
        return horizontal(model[f][foot].translation() - model[f - 1][foot].translation(), up).norm() * r.fps / leg;
      };
      source_slide += slide(r.source, source_foot, r.rig.source_up, r.rig.source_leg_length);
      target_slide += slide(r.target, target_foot, r.rig.target_up, r.rig.target_leg_length);
      ++frames;
    }
    if (frames == 0) continue;
    EXPECT_LE(target_slide / frames, source_slide / frames + 0.005) << "side " << side << ", " << frames << " frames";
    std::printf("figure: side %d, %d contact frames, sliding %.5f leg lengths/s, source %.5f\n", side, frames,
                target_slide / frames, source_slide / frames);
    // The target's own contacts, found the same way, differ only within two frames of a source touch-down or
    // lift-off (where the feet's height and speed cross the thresholds a frame apart).
    std::vector<Eigen::Vector3d> feet;
    for (const auto& model : r.target) feet.push_back(model[target_foot].translation());
    const std::vector<char> target_contact = foot_contacts(feet, r.rig.target_up, r.rig.target_leg_length, r.fps);
    for (std::size_t f = 0; f < contact.size(); ++f) {
      if (target_contact[f] == contact[f]) continue;
      bool near_change = false;
      for (std::size_t g = f > 2 ? f - 2 : 0; g + 1 < contact.size() && g < f + 2; ++g)
        near_change = near_change || contact[g] != contact[g + 1];
      EXPECT_TRUE(near_change) << "side " << side << ", frame " << f;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SharedData, RetargetPair,
                         ::testing::Values(PairCase{"bvh/cmu/01_01.bvh", "builtin:"},
                                           PairCase{testing::kBandaiWalk, "builtin:"},
                                           PairCase{"builtin:", "skinned/gltf/CesiumMan/cesium_man.gltf"},
                                           PairCase{"builtin:", "skinned/gltf/RiggedFigure/RiggedFigure.glb"},
                                           PairCase{"builtin:", "skinned/gltf/Robot/robot.glb"},
                                           PairCase{"bvh/misc/mixamo_test_freebvh.bvh", testing::kBandaiWalk},
                                           PairCase{"bvh/lafan1/Geno_stance.bvh", "builtin:"},
                                           PairCase{testing::kBandaiStyledWalk, "skinned/gltf/Greenman/greenman.glb",
                                                    "retarget/greenman.humanoid.json"}),
                         [](const ::testing::TestParamInfo<PairCase>& pair) {
                           std::string name = std::to_string(pair.index) + "_" +
                                              std::filesystem::path(pair.param.source).stem().string() + "_to_" +
                                              std::filesystem::path(pair.param.target).stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(Retarget, TheBuiltInWalkOntoItselfIsTheWalk) {
  const Character c = builtin_character();
  const Pose rest = rest_pose(c.skeleton);
  const HumanoidMap map = detect_humanoid_map(c.skeleton, rest).map;
  const RetargetRig rig =
      build_retarget_rig({&c.skeleton, &map, &rest, c.layout()}, {&c.skeleton, &map, &rest, c.layout()});
  EXPECT_DOUBLE_EQ(rig.leg_ratio, 1.0);
  const RetargetedFrames frames = retarget_clip(rig, c.clips.front(), {.fps = 30.0, .plant_feet = false});
  const ClipPlayer player(c.skeleton, c.clips.front());
  Pose expected(c.skeleton.joint_count());
  for (const PoseKey& key : frames.keys.keys) {
    player.sample(key.time, WrapMode::Clamp, expected);
    for (int j = 0; j < c.skeleton.joint_count(); ++j) {
      EXPECT_LT(key.pose.rotations[j].angularDistance(expected.rotations[j]), 1e-9) << c.skeleton.joint(j).name;
      EXPECT_LT((key.pose.translations[j] - expected.translations[j]).norm(), 1e-9) << c.skeleton.joint(j).name;
    }
  }
}

// The built-in walk onto `changed`, the built-in skeleton in another rest pose or frame, without planting:
// every bone between two mapped roles points exactly where the source's does once turned into the source's
// world. Returns the frames.
RetargetedFrames expect_exact_directions(const Skeleton& changed) {
  const Character c = builtin_character();
  const Pose rest = rest_pose(c.skeleton), changed_rest = rest_pose(changed);
  const HumanoidMap map = detect_humanoid_map(c.skeleton, rest).map;
  const HumanoidMap changed_map = detect_humanoid_map(changed, changed_rest).map;
  EXPECT_TRUE(changed_map.missing_core_roles().empty());
  const RetargetRig rig = build_retarget_rig({&c.skeleton, &map, &rest}, {&changed, &changed_map, &changed_rest});
  const RetargetedFrames frames = retarget_clip(rig, c.clips.front(), {.fps = 30.0, .plant_feet = false});
  const ClipPlayer player(c.skeleton, c.clips.front());
  Pose source(c.skeleton.joint_count());
  for (const PoseKey& key : frames.keys.keys) {
    player.sample(key.time, WrapMode::Clamp, source);
    const std::vector<Transform> from = model_of(c.skeleton, source), to = model_of(changed, key.pose);
    for (auto [a, b] : {std::pair{"LeftArm", "LeftForeArm"},
                        {"RightForeArm", "RightHand"},
                        {"LeftUpLeg", "LeftLeg"},
                        {"RightFoot", "RightToeBase"},
                        {"Spine2", "Head"}}) {
      const int i = *c.skeleton.find(a), k = *c.skeleton.find(b), ci = *changed.find(a), ck = *changed.find(b);
      const Eigen::Vector3d expected = (from[k].translation() - from[i].translation()).normalized();
      const Eigen::Vector3d got =
          rig.target_from_source.inverse() * (to[ck].translation() - to[ci].translation()).normalized();
      EXPECT_LT((got - expected).norm(), 1e-9) << a << " at " << key.time << " s";
    }
  }
  return frames;
}

TEST(Retarget, TPoseMotionOnAnAPoseCharacterKeepsItsBoneDirections) {
  // The arms 40 degrees down in the target's rest pose.
  const Character builtin = builtin_character();
  Skeleton a_pose;
  for (Joint joint : builtin.skeleton.joints()) {
    if (joint.name == "LeftArm")
      joint.rest_rotation = Eigen::AngleAxisd(-40.0 * kDegreesToRadians, Eigen::Vector3d::UnitZ());
    if (joint.name == "RightArm")
      joint.rest_rotation = Eigen::AngleAxisd(40.0 * kDegreesToRadians, Eigen::Vector3d::UnitZ());
    a_pose.add_joint(joint);
  }
  for (const EndSite& site : builtin.skeleton.end_sites()) a_pose.add_end_site(site);
  expect_exact_directions(a_pose);
}

TEST(Retarget, AZUpCharacterFacingAnotherWayWithOtherJointFramesKeepsItsBoneDirections) {
  // The body turned to Z-up and a quarter turn about its up axis, and every joint's frame turned by its own
  // twist T_j (rest rotation T_parent^-1 T_j, offsets T_parent^-1 offset), so the same body stands there with
  // joint axes of its own, as a glTF export of a BVH rig has.
  const Character character = builtin_character();
  const Skeleton& builtin = character.skeleton;
  const Eigen::Quaterniond z_up =
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX());
  const auto twist = [](int j) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * j + 0.2, Eigen::Vector3d(1, 2, 3).normalized()));
  };
  Skeleton turned;
  for (int j = 0; j < builtin.joint_count(); ++j) {
    Joint joint = builtin.joint(j);
    if (joint.parent < 0) {
      joint.rest_rotation = z_up * twist(j);
      joint.offset = z_up * joint.offset;
    } else {
      joint.rest_rotation = twist(joint.parent).inverse() * twist(j);
      joint.offset = twist(joint.parent).inverse() * joint.offset;
    }
    turned.add_joint(joint);
  }
  for (EndSite site : builtin.end_sites()) {
    site.offset = twist(site.parent).inverse() * site.offset;
    turned.add_end_site(site);
  }
  expect_exact_directions(turned);
}

// The built-in skeleton with its three spine joints (Spine, Spine1, Spine2: 34 cm) replaced by `spine`, the
// last of them named Spine2 (the chest).
Skeleton with_spine(const std::vector<std::pair<std::string, double>>& spine) {
  const Character c = builtin_character();
  Skeleton out;
  const auto parent_name = [&](const Joint& j) {
    return j.parent < 0 ? std::string() : c.skeleton.joint(j.parent).name;
  };
  for (const Joint& source : c.skeleton.joints()) {
    if (source.name == "Spine" || source.name == "Spine1") continue;
    if (source.name == "Spine2") {
      for (const auto& [name, height] : spine) {  // each on the joint before: the hips, then the spine
        Joint joint = source;
        joint.name = name;
        joint.parent = out.joint_count() - 1;
        joint.offset = Eigen::Vector3d(0, height, 0);
        out.add_joint(joint);
      }
      continue;
    }
    Joint joint = source;
    joint.parent = joint.parent < 0 ? -1 : *out.find(parent_name(source));
    out.add_joint(joint);
  }
  for (EndSite site : c.skeleton.end_sites()) {
    site.parent = *out.find(c.skeleton.joint(site.parent).name);
    out.add_end_site(site);
  }
  return out;
}

TEST(Retarget, ThreeSpineJointsOntoOneOrFiveShareTheTurn) {
  const Skeleton one = with_spine({{"Spine2", 34.0}});
  EXPECT_EQ(detect_humanoid_map(one, rest_pose(one)).map.chain(R::Spine).size(), 1u);
  expect_exact_directions(one);
  const Skeleton five =
      with_spine({{"Spine", 10.0}, {"SpineA", 6.0}, {"SpineB", 6.0}, {"SpineC", 6.0}, {"Spine2", 6.0}});
  EXPECT_EQ(detect_humanoid_map(five, rest_pose(five)).map.chain(R::Spine).size(), 5u);
  // The turn from the hips to the chest is spread over the five: none takes more than half of it.
  const RetargetedFrames frames = expect_exact_directions(five);
  for (const PoseKey& key : frames.keys.keys) {
    Eigen::Quaterniond total = Eigen::Quaterniond::Identity();
    for (const char* name : {"Spine", "SpineA", "SpineB", "SpineC", "Spine2"})
      total = total * key.pose.rotations[*five.find(name)];
    const double whole = Eigen::AngleAxisd(total).angle();
    for (const char* name : {"Spine", "SpineA", "SpineB", "SpineC", "Spine2"})
      EXPECT_LE(Eigen::AngleAxisd(key.pose.rotations[*five.find(name)]).angle(), 0.5 * whole + 1e-9) << name;
  }
}

// Hand goals: the built-in walk onto the built-in skeleton with a shorter upper arm and a longer forearm. Each
// hand then reaches as far, in arm lengths, and the same way from its upper arm as the source's, and keeps
// its retargeted world rotation; without goals the reach differs where the elbow bends.
TEST(Retarget, HandGoalsReachAsFarInArmLengthsAsTheSource) {
  const Character c = builtin_character();
  Skeleton long_forearms;
  for (Joint joint : c.skeleton.joints()) {
    if (joint.name == "LeftForeArm" || joint.name == "RightForeArm") joint.offset *= 0.8;
    if (joint.name == "LeftHand" || joint.name == "RightHand") joint.offset *= 1.3;
    long_forearms.add_joint(joint);
  }
  for (const EndSite& site : c.skeleton.end_sites()) long_forearms.add_end_site(site);
  const Pose rest = rest_pose(c.skeleton), target_rest = rest_pose(long_forearms);
  const HumanoidMap map = detect_humanoid_map(c.skeleton, rest).map;
  const HumanoidMap target_map = detect_humanoid_map(long_forearms, target_rest).map;
  const RetargetRig rig = build_retarget_rig({&c.skeleton, &map, &rest, c.layout()},
                                             {&long_forearms, &target_map, &target_rest, c.layout()});
  ASSERT_GE(rig.target_hands[0], 0);
  ASSERT_GE(rig.target_hands[1], 0);
  EXPECT_NEAR(rig.arm_ratio, 1.0, 0.1);
  const RetargetedFrames plain = retarget_clip(rig, c.clips.front(), {.fps = 30.0});
  const RetargetedFrames goals = retarget_clip(rig, c.clips.front(), {.fps = 30.0, .hand_goals = true});
  ASSERT_EQ(plain.keys.keys.size(), goals.keys.keys.size());
  const ClipPlayer player(c.skeleton, c.clips.front());
  Pose source(c.skeleton.joint_count());
  double worst_with = 0.0, worst_without = 0.0, worst_turn = 0.0;
  for (std::size_t f = 0; f < goals.keys.keys.size(); ++f) {
    player.sample(goals.keys.keys[f].time, WrapMode::Clamp, source);
    const std::vector<Transform> from = model_of(c.skeleton, source);
    const std::vector<Transform> with = model_of(long_forearms, goals.keys.keys[f].pose);
    const std::vector<Transform> without = model_of(long_forearms, plain.keys.keys[f].pose);
    for (int side = 0; side < 2; ++side) {
      const int upper = rig.target_upper_arms[side], hand = rig.target_hands[side];
      const Eigen::Vector3d goal =
          rig.arm_ratio * (rig.target_from_source * (from[rig.source_hands[side]].translation() -
                                                     from[rig.source_upper_arms[side]].translation()));
      const auto miss = [&](const std::vector<Transform>& model) {
        return (model[hand].translation() - model[upper].translation() - goal).norm() / rig.target_leg_length;
      };
      worst_with = std::max(worst_with, miss(with));
      worst_without = std::max(worst_without, miss(without));
      const Eigen::Quaterniond turn_with(with[hand].linear()), turn_without(without[hand].linear());
      worst_turn = std::max(worst_turn, turn_with.angularDistance(turn_without));
    }
  }
  std::printf("figure: hands off their goals by at most %.5f leg lengths with goals, %.5f without\n", worst_with,
              worst_without);
  EXPECT_LT(worst_with, 2e-3);
  EXPECT_GT(worst_without, 10.0 * worst_with);
  EXPECT_LT(worst_turn, 1e-9);
}

TEST(Retarget, ARigThatIsNotHumanoidIsRefused) {
  const Character c = builtin_character();
  const Pose rest = rest_pose(c.skeleton);
  const HumanoidMap map = detect_humanoid_map(c.skeleton, rest).map;
  HumanoidMap legless = map;
  legless.roles[static_cast<int>(R::LeftLowerLeg)].clear();
  EXPECT_THROW(build_retarget_rig({&c.skeleton, &map, &rest}, {&c.skeleton, &legless, &rest}), std::invalid_argument);
  const Pose wrong(3);
  EXPECT_THROW(build_retarget_rig({&c.skeleton, &map, &wrong}, {&c.skeleton, &map, &rest}), std::invalid_argument);
}

TEST(Retarget, TheJobRefusesBuffersThatDoNotFit) {
  const Character c = builtin_character();
  const Pose rest = rest_pose(c.skeleton);
  const HumanoidMap map = detect_humanoid_map(c.skeleton, rest).map;
  const RetargetRig rig =
      build_retarget_rig({&c.skeleton, &map, &rest, c.layout()}, {&c.skeleton, &map, &rest, c.layout()});
  RetargetWorkspace workspace;
  Pose out;
  const Pose too_small(2);
  EXPECT_FALSE(RetargetJob({&rig, &too_small, {}, &workspace, &out}).run());
  EXPECT_FALSE(RetargetJob({&rig, &rest, {}, nullptr, &out}).run());
  EXPECT_TRUE(RetargetJob({&rig, &rest, {}, &workspace, &out}).run());
  EXPECT_EQ(out.joint_count(), c.skeleton.joint_count());
}

}  // namespace
}  // namespace marionette
