#include "marionette/animation/keys.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "support/pose_keys.hpp"

namespace marionette {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using namespace marionette::testing;

// Angular velocity in the joint's frame, from the rotation over [t, t + dt] (dt may be negative).
Vector3d angular_velocity(const Quaterniond& at_t, const Quaterniond& at_t_plus_dt, double dt) {
  const Eigen::AngleAxisd aa(at_t.conjugate() * at_t_plus_dt);
  double angle = aa.angle();
  Vector3d axis = aa.axis();
  if (angle > std::numbers::pi) angle -= 2 * std::numbers::pi;
  return axis * angle / dt;
}

TEST(Keys, KeysAreHitExactly) {
  const Skeleton s = three_joints();
  for (bool loop : {false, true}) {
    RawPoseKeys c = big_moves(s);
    c.loop = loop;
    for (std::size_t k = 0; k < c.keys.size(); ++k) {
      // Looping, the key at the end of the cycle is the first key again.
      const PoseKey& key = loop && k + 1 == c.keys.size() ? c.keys.front() : c.keys[k];
      const Pose p = sample(s, c, c.keys[k].time);
      for (int j = 0; j < s.joint_count(); ++j) {
        EXPECT_LT(rotation_distance(p.rotations[j], key.pose.rotations[j]), 1e-12) << k << " " << j;
        EXPECT_LT((p.translations[j] - key.pose.translations[j]).norm(), 1e-12) << k << " " << j;
      }
    }
  }
}

TEST(Keys, VelocityIsContinuousThroughTheKeys) {
  const Skeleton s = three_joints();
  for (bool loop : {false, true}) {
    RawPoseKeys c = big_moves(s);
    c.loop = loop;
    const double h = 1e-6;
    int moving = 0;  // keys where the arm passes through at speed (where it turns back its velocity is zero)
    // Every key but the ends of a clip that does not loop; a looping clip's last key is its first again.
    for (std::size_t k = loop ? 0 : 1; k + 1 < c.keys.size(); ++k) {
      const double t = c.keys[k].time;
      const Pose at = sample(s, c, t), before = sample(s, c, t - h), after = sample(s, c, t + h);
      for (int j = 0; j < 2; ++j) {
        const Vector3d left = (at.translations[j] - before.translations[j]) / h;
        const Vector3d right = (after.translations[j] - at.translations[j]) / h;
        EXPECT_LT((left - right).norm(), 1e-4 * (1.0 + left.norm())) << "translation, key " << k << " joint " << j;
        const Vector3d w_left = angular_velocity(at.rotations[j], before.rotations[j], -h);
        const Vector3d w_right = angular_velocity(at.rotations[j], after.rotations[j], h);
        EXPECT_LT((w_left - w_right).norm(), 1e-4 * (1.0 + w_left.norm())) << "rotation, key " << k << " joint " << j;
        if (j == 1 && w_left.norm() > 0.1) ++moving;
      }
    }
    EXPECT_GE(moving, 3);
  }
}

TEST(Keys, VelocityIsContinuousBetweenKeysAndTheMotionIsSmooth) {
  const Skeleton s = three_joints();
  const RawPoseKeys c = big_moves(s);
  // No jumps anywhere: at 1 ms steps no joint turns by more than its peak speed allows.
  Pose previous = sample(s, c, 0.0);
  for (double t = 0.001; t <= 4.0; t += 0.001) {
    const Pose p = sample(s, c, t);
    for (int j = 0; j < 2; ++j) EXPECT_LT(rotation_distance(p.rotations[j], previous.rotations[j]), 0.05) << t;
    previous = p;
  }
}

TEST(Keys, A350DegreeTurnGoesTheWayTheKeysSay) {
  const Skeleton s = three_joints();
  RawPoseKeys c;
  c.length = 5.0;
  const double yaws[] = {0, 90, 180, 270, 350};
  const double times[] = {0, 1, 1.5, 3, 5};
  for (int k = 0; k < 5; ++k)
    c.keys.push_back(key_at(s, times[k], turn(yaws[k], {0, 1, 0}), {0, 1, 0}, turn(0, {1, 0, 0})));
  for (KeyInterpolation interpolation : {KeyInterpolation::Spline, KeyInterpolation::Linear}) {
    for (PoseKey& k : c.keys) k.interpolation = interpolation;
    double yaw = 0.0, previous = 0.0;
    for (double t = 0.0; t <= 5.0 + 1e-9; t += 0.01) {
      const Quaterniond q = sample(s, c, t).rotations[0];
      // Yaw about +y, unwrapped to stay continuous.
      const double raw = 2.0 * std::atan2(q.y(), q.w()) / kDegreesToRadians;
      yaw = unwrap_angle(raw, previous, 360.0);
      EXPECT_GE(yaw, previous - 1e-9) << t;
      previous = yaw;
    }
    EXPECT_NEAR(yaw, 350.0, 1e-6);
  }
}

TEST(Keys, StepHoldsLinearInterpolatesEaseStopsTheMotion) {
  const Skeleton s = three_joints();
  RawPoseKeys c;
  c.length = 2.0;
  c.keys.push_back(key_at(s, 0.0, turn(0, {0, 1, 0}), {0, 0, 0}, turn(0, {1, 0, 0}), KeyInterpolation::Step));
  c.keys.push_back(key_at(s, 1.0, turn(90, {0, 1, 0}), {2, 0, 0}, turn(0, {1, 0, 0}), KeyInterpolation::Linear));
  c.keys.push_back(key_at(s, 2.0, turn(180, {0, 1, 0}), {4, 0, 0}, turn(0, {1, 0, 0})));
  EXPECT_LT((sample(s, c, 0.99).translations[0]).norm(), 1e-12);
  EXPECT_NEAR(sample(s, c, 1.5).translations[0].x(), 3.0, 1e-12);
  EXPECT_NEAR(rotation_distance(sample(s, c, 1.5).rotations[0], turn(135, {0, 1, 0})), 0.0, 1e-12);
  // Held outside the keys.
  EXPECT_NEAR(sample(s, c, 7.0).translations[0].x(), 4.0, 1e-12);
  EXPECT_NEAR(sample(s, c, -1.0).translations[0].x(), 0.0, 1e-12);
  c.keys[1].ease_out = true;
  c.keys[2].ease_in = true;
  const double h = 1e-6;
  EXPECT_LT(std::abs(sample(s, c, 1.0 + h).translations[0].x() - 2.0) / h, 1e-4);
  EXPECT_LT(std::abs(sample(s, c, 2.0 - h).translations[0].x() - 4.0) / h, 1e-4);
  EXPECT_NEAR(sample(s, c, 1.5).translations[0].x(), 3.0, 1e-12);  // symmetric ease: half way at half time
}

TEST(Keys, LoopWrapsAndAKeyAtTheEndIsTheFirstAgain) {
  const Skeleton s = three_joints();
  RawPoseKeys c = big_moves(s);
  c.loop = true;
  const Pose a = sample(s, c, 0.7), b = sample(s, c, 0.7 + 4.0), d = sample(s, c, 0.7 - 8.0);
  EXPECT_LT(rotation_distance(a.rotations[1], b.rotations[1]), 1e-9);
  EXPECT_LT(rotation_distance(a.rotations[1], d.rotations[1]), 1e-9);
  // Without the closing key the last key moves on to the first over the rest of the cycle.
  c.keys.pop_back();
  const Pose mid = sample(s, c, 3.6);
  EXPECT_GT(rotation_distance(mid.rotations[1], c.keys.back().pose.rotations[1]), 1e-3);
  EXPECT_LT(rotation_distance(sample(s, c, 4.0).rotations[1], c.keys.front().pose.rotations[1]), 1e-12);
}

TEST(Keys, ValidateAndEditing) {
  const Skeleton s = three_joints();
  RawPoseKeys c = big_moves(s);
  EXPECT_EQ(validate_pose_keys(c, s.joint_count()), "");
  EXPECT_NE(validate_pose_keys(c, 2), "");
  RawPoseKeys bad = c;
  bad.keys[2].time = 0.1;
  EXPECT_NE(validate_pose_keys(bad, s.joint_count()), "");
  bad = c;
  bad.keys[1].pose.translations[0].x() = std::nan("");
  EXPECT_NE(validate_pose_keys(bad, s.joint_count()), "");
  bad = c;
  bad.fps = 0;
  EXPECT_NE(validate_pose_keys(bad, s.joint_count()), "");
  // A pose of the wrong size is refused by the builder rather than read out of bounds.
  bad = c;
  bad.keys[3].pose = Pose(1);
  EXPECT_THROW(PoseKeysBuilder{}(s, bad), std::invalid_argument);

  const std::size_t count = c.keys.size();
  EXPECT_EQ(set_key(c, key_at(s, 1.5, turn(1, {0, 1, 0}), {0, 0, 0}, turn(0, {1, 0, 0}))), 2);
  EXPECT_EQ(c.keys.size(), count);
  EXPECT_EQ(set_key(c, key_at(s, 1.0, turn(1, {0, 1, 0}), {0, 0, 0}, turn(0, {1, 0, 0}))), 2);
  EXPECT_EQ(c.keys.size(), count + 1);
  const Quaterniond moved = c.keys[1].pose.rotations[1];
  EXPECT_EQ(move_key(c, 1, 3.9), static_cast<int>(c.keys.size()) - 2);
  EXPECT_EQ(c.keys[c.keys.size() - 2].pose.rotations[1].coeffs(), moved.coeffs());
  EXPECT_EQ(move_key(c, 0, -5.0), 0);
  EXPECT_EQ(c.keys[0].time, 0.0);
  EXPECT_EQ(move_key(c, 99, 1.0), -1);
  EXPECT_EQ(validate_pose_keys(c, s.joint_count()), "");
  c.keys[0].time = 3.5;
  sort_keys(c);
  EXPECT_EQ(validate_pose_keys(c, s.joint_count()), "");
  // Into an empty clip (the insert reallocates) and in front of a full one.
  RawPoseKeys fresh;
  EXPECT_EQ(set_key(fresh, key_at(s, 2.0, turn(1, {0, 1, 0}), {0, 0, 0}, turn(0, {1, 0, 0}))), 0);
  EXPECT_EQ(set_key(fresh, key_at(s, 1.0, turn(1, {0, 1, 0}), {0, 0, 0}, turn(0, {1, 0, 0}))), 0);
  EXPECT_EQ(set_key(fresh, key_at(s, 3.0, turn(1, {0, 1, 0}), {0, 0, 0}, turn(0, {1, 0, 0}))), 2);
  fresh.keys.shrink_to_fit();
  EXPECT_EQ(move_key(fresh, 0, 5.0), 2);
  EXPECT_EQ(fresh.keys[2].time, 5.0);
  // Without keys: the rest pose.
  RawPoseKeys none;
  EXPECT_TRUE(sample(s, none, 1.0).translations[0].isApprox(Vector3d(0, 1, 0)));
}

TEST(Keys, SameMotionSeesEveryChangeThatPlaysDifferently) {
  const Skeleton s = three_joints();
  const RawPoseKeys c = big_moves(s);
  RawPoseKeys other = c;
  other.name = "renamed";
  other.fps = 24.0;
  EXPECT_TRUE(same_motion(c, other));
  const auto changed = [&](auto edit) {
    RawPoseKeys d = c;
    edit(d);
    return !same_motion(c, d);
  };
  EXPECT_TRUE(changed([](RawPoseKeys& d) { d.loop = true; }));
  EXPECT_TRUE(changed([](RawPoseKeys& d) { d.length = 5.0; }));
  EXPECT_TRUE(changed([](RawPoseKeys& d) { d.keys.pop_back(); }));
  EXPECT_TRUE(changed([](RawPoseKeys& d) { d.keys[2].time = 1.6; }));
  EXPECT_TRUE(changed([](RawPoseKeys& d) { d.keys[2].interpolation = KeyInterpolation::Linear; }));
  EXPECT_TRUE(changed([](RawPoseKeys& d) { d.keys[2].ease_in = true; }));
  EXPECT_TRUE(changed([](RawPoseKeys& d) { d.keys[2].ease_out = true; }));
  EXPECT_TRUE(changed([](RawPoseKeys& d) { d.keys[2].pose.translations[1].x() += 1e-9; }));
  EXPECT_TRUE(changed([](RawPoseKeys& d) { d.keys[2].pose.rotations[2] = turn(3, {0, 1, 0}); }));
}

}  // namespace
}  // namespace marionette
