#pragma once
// Pose keys on a small skeleton, for the tests of keys, their sampling and their export.
#include <gtest/gtest.h>

#include "marionette/animation/keys.hpp"
#include "marionette/animation/pose_keys_animation.hpp"
#include "marionette/math/transform.hpp"
#include "marionette/skeleton/channel_layout.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette::testing {

// A root, a child and a grandchild.
inline Skeleton three_joints() {
  Skeleton s;
  s.add_joint({"root", -1, {0, 1, 0}});
  s.add_joint({"arm", 0, {1, 0, 0}});
  s.add_joint({"hand", 1, {1, 0, 0}});
  s.add_end_site({2, {0.5, 0, 0}});
  return s;
}

// three_joints' BVH channels: the root has six (ZXY rotations), the child is in YXZ order and the grandchild has
// none (as a glTF node would be).
inline ChannelLayout three_joints_layout() {
  using C = Channel;
  return ChannelLayout({{C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Xrotation, C::Yrotation},
                        {C::Yrotation, C::Xrotation, C::Zrotation},
                        {}});
}

inline Eigen::Quaterniond turn(double degrees, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * kDegreesToRadians, axis.normalized()));
}

inline PoseKey key_at(const Skeleton& s, double time, const Eigen::Quaterniond& root,
                      const Eigen::Vector3d& root_position, const Eigen::Quaterniond& arm,
                      KeyInterpolation interpolation = KeyInterpolation::Spline) {
  PoseKey k;
  k.time = time;
  k.pose = rest_pose(s);
  k.pose.rotations[0] = root;
  k.pose.translations[0] = root_position;
  k.pose.rotations[1] = arm;
  k.pose.rotations[2] = turn(20.0 * time, {0, 0, 1});
  k.interpolation = interpolation;
  return k;
}

// Unevenly spaced keys far apart: half turns of the arm about changing axes, the root travelling and turning.
inline RawPoseKeys big_moves(const Skeleton& s) {
  RawPoseKeys c;
  c.length = 4.0;
  c.keys.push_back(key_at(s, 0.0, turn(0, {0, 1, 0}), {0, 1, 0}, turn(0, {1, 0, 0})));
  c.keys.push_back(key_at(s, 0.4, turn(80, {0, 1, 0}), {2, 1.5, 0}, turn(150, {1, 1, 0})));
  c.keys.push_back(key_at(s, 1.5, turn(170, {0, 1, 0.2}), {3, 1, 4}, turn(-120, {0, 0, 1})));
  c.keys.push_back(key_at(s, 1.9, turn(-100, {0.3, 1, 0}), {-1, 0.5, 2}, turn(100, {1, -1, 1})));
  c.keys.push_back(key_at(s, 3.2, turn(10, {1, 1, 1}), {0, 1, 0}, turn(10, {0, 1, 0})));
  c.keys.push_back(key_at(s, 4.0, turn(0, {0, 1, 0}), {0, 1, 0}, turn(0, {1, 0, 0})));
  return c;
}

inline double rotation_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

// The keys built and sampled at one time.
inline Pose sample(const Skeleton& s, const RawPoseKeys& c, double t) {
  const PoseKeysAnimation a = PoseKeysBuilder{}(s, c);
  Pose p(s.joint_count());
  EXPECT_TRUE((PoseKeysSamplingJob{&a, t, &p}.run()));
  return p;
}

}  // namespace marionette::testing
