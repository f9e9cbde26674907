#include "marionette/animation/pose_keys_animation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace marionette {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::Vector4d;

Skeleton two_joints() {
  Skeleton s;
  s.add_joint({"root", -1, {0, 1, 0}});
  s.add_joint({"arm", 0, {1, 0, 0}});
  return s;
}

Quaterniond turn(double radians, const Vector3d& axis) {
  return Quaterniond(Eigen::AngleAxisd(radians, axis.normalized()));
}

// Random keys on both joints: spline segments with some holds and eases, uneven spacing. The arm turns about
// one fixed axis by `angles`, the root travels to `positions`.
RawPoseKeys random_keys(std::mt19937& rng, const Skeleton& s, int count, bool with_linear) {
  std::uniform_real_distribution<double> gap(0.05, 1.0), value(-3.0, 3.0), step(-2.5, 2.5), chance(0.0, 1.0);
  RawPoseKeys keys;
  double time = 0.0, angle = 0.0;
  for (int k = 0; k < count; ++k) {
    PoseKey key;
    key.time = time;
    key.pose = rest_pose(s);
    key.pose.translations[0] = Vector3d(value(rng), value(rng), value(rng));
    // Steps under 180 degrees, so that every neighbouring pair is joined the way the angles go.
    angle += step(rng);
    key.pose.rotations[1] = turn(angle, {1, 2, 3});
    const double pick = chance(rng);
    key.interpolation = pick < 0.1                  ? KeyInterpolation::Step
                        : with_linear && pick < 0.3 ? KeyInterpolation::Linear
                                                    : KeyInterpolation::Spline;
    key.ease_in = chance(rng) < 0.15;
    key.ease_out = chance(rng) < 0.15;
    keys.keys.push_back(std::move(key));
    time += gap(rng);
  }
  keys.length = keys.keys.back().time;
  return keys;
}

// The arm's angle about the keys' axis, unwrapped to the turn nearest `near`.
double arm_angle(const Quaterniond& q, double near) {
  const Vector3d axis = Vector3d(1, 2, 3).normalized();
  const double raw = 2.0 * std::atan2(q.vec().dot(axis), q.w());
  return near + std::remainder(raw - near, 2.0 * std::numbers::pi);
}

Pose sample(const PoseKeysAnimation& a, double t) {
  Pose p(a.joint_count());
  EXPECT_TRUE((PoseKeysSamplingJob{&a, t, &p}.run()));
  return p;
}

// The header's promise: spline tangents never overshoot. Between two keys whose values (per translation
// component, and the angle about a fixed axis) are monotone the curve is monotone and stays between them, so
// a key where the motion stops or turns back is an extremum of the curve.
TEST(PoseKeysAnimation, SplineTangentsNeverOvershoot) {
  std::mt19937 rng(7);
  const Skeleton s = two_joints();
  int checked_segments = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const RawPoseKeys keys = random_keys(rng, s, 2 + trial % 9, false);
    const PoseKeysAnimation a = PoseKeysBuilder{}(s, keys);
    double key_angle = 0.0;
    for (std::size_t k = 0; k + 1 < keys.keys.size(); ++k) {
      const PoseKey &from = keys.keys[k], &to = keys.keys[k + 1];
      key_angle = arm_angle(from.pose.rotations[1], key_angle);
      const double next_angle = arm_angle(to.pose.rotations[1], key_angle);
      // Per component: the two key values and the curve's values from one to the other.
      std::vector<double> previous;
      for (int i = 0; i <= 64; ++i) {
        const double t = from.time + (to.time - from.time) * i / 64.0;
        const Pose p = sample(a, t);
        const std::vector<double> now = {p.translations[0].x(), p.translations[0].y(), p.translations[0].z(),
                                         arm_angle(p.rotations[1], key_angle)};
        const std::vector<double> start = {from.pose.translations[0].x(), from.pose.translations[0].y(),
                                           from.pose.translations[0].z(), key_angle};
        const std::vector<double> end = {to.pose.translations[0].x(), to.pose.translations[0].y(),
                                         to.pose.translations[0].z(), next_angle};
        for (std::size_t c = 0; c < now.size(); ++c) {
          const double lo = std::min(start[c], end[c]), hi = std::max(start[c], end[c]);
          ASSERT_GE(now[c], lo - 1e-9) << "trial " << trial << " key " << k << " component " << c << " t " << t;
          ASSERT_LE(now[c], hi + 1e-9) << "trial " << trial << " key " << k << " component " << c << " t " << t;
          if (!previous.empty()) {
            const double direction = end[c] >= start[c] ? 1.0 : -1.0;
            ASSERT_GE(direction * (now[c] - previous[c]), -1e-9)
                << "not monotone: trial " << trial << " key " << k << " component " << c << " t " << t;
          }
        }
        previous = now;
      }
      ++checked_segments;
    }
  }
  EXPECT_GT(checked_segments, 800);
}

// The analytic one-sided velocities against one-sided differences of the sampled curve, at the keys and
// between them.
TEST(PoseKeysAnimation, VelocityIsTheCurvesDerivative) {
  std::mt19937 rng(11);
  const Skeleton s = two_joints();
  // Second-order one-sided differences: f'(t) = (-3 f(t) + 4 f(t + h) - f(t + 2h)) / 2h + O(h^2).
  const double h = 1e-5;
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    RawPoseKeys keys = random_keys(rng, s, 3 + trial % 6, true);
    keys.loop = trial % 2 == 1;
    keys.length = keys.keys.back().time + (keys.loop ? 0.7 : 0.0);
    const PoseKeysAnimation a = PoseKeysBuilder{}(s, keys);
    Pose at(2);
    PoseKeysSamplingJob::Velocity after, before;
    const auto aligned = [](const Quaterniond& q, const Quaterniond& to) {
      return q.dot(to) < 0.0 ? Vector4d(-q.coeffs()) : Vector4d(q.coeffs());
    };
    // Each time, and whether the pose jumps there (a key after a hold).
    std::vector<std::pair<double, bool>> times;
    for (std::size_t k = 0; k < keys.keys.size(); ++k) {
      const PoseKey* previous = k > 0 ? &keys.keys[k - 1] : keys.loop ? &keys.keys.back() : nullptr;
      times.emplace_back(keys.keys[k].time, previous != nullptr && previous->interpolation == KeyInterpolation::Step);
    }
    for (int i = 0; i < 30; ++i) times.emplace_back(keys.length * (i + 0.5) / 30.0, false);
    for (const auto& [t, jumps] : times) {
      ASSERT_TRUE((PoseKeysSamplingJob{&a, t, &at, &after, SampleSide::After}.run()));
      ASSERT_TRUE((PoseKeysSamplingJob{&a, t, &at, &before, SampleSide::Before}.run()));
      const Pose ahead = sample(a, t + h), ahead2 = sample(a, t + 2 * h);
      const Pose behind = sample(a, t - h), behind2 = sample(a, t - 2 * h);
      for (int j = 0; j < 2; ++j) {
        const Vector3d forward =
            (-3 * at.translations[j] + 4 * ahead.translations[j] - ahead2.translations[j]) / (2 * h);
        const Vector3d backward =
            (3 * at.translations[j] - 4 * behind.translations[j] + behind2.translations[j]) / (2 * h);
        const double scale = 1.0 + forward.norm() + backward.norm();
        EXPECT_LT((after.translations[j] - forward).norm(), 1e-4 * scale) << trial << " t " << t << " joint " << j;
        if (!jumps) {
          EXPECT_LT((before.translations[j] - backward).norm(), 1e-4 * scale) << trial << " t " << t << " joint " << j;
        }
        const Vector4d q = at.rotations[j].coeffs();
        const Quaterniond& r = at.rotations[j];
        const Vector4d rotation_forward =
            (-3 * q + 4 * aligned(ahead.rotations[j], r) - aligned(ahead2.rotations[j], r)) / (2 * h);
        const Vector4d rotation_backward =
            (3 * q - 4 * aligned(behind.rotations[j], r) + aligned(behind2.rotations[j], r)) / (2 * h);
        const double rotation_scale = 1.0 + rotation_forward.norm() + rotation_backward.norm();
        EXPECT_LT((after.rotations[j] - rotation_forward).norm(), 1e-4 * rotation_scale)
            << trial << " t " << t << " joint " << j;
        if (!jumps) {
          EXPECT_LT((before.rotations[j] - rotation_backward).norm(), 1e-4 * rotation_scale)
              << trial << " t " << t << " joint " << j;
        }
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 2000);
}

TEST(PoseKeysAnimation, WithoutKeysTheRestPoseAndBadKeysAreRefusedAtBuildTime) {
  Skeleton s = two_joints();
  const PoseKeysAnimation empty = PoseKeysBuilder{}(s, RawPoseKeys{});
  const Pose rest = sample(empty, 1.0);
  EXPECT_TRUE(rest.translations[0].isApprox(Vector3d(0, 1, 0)));
  EXPECT_TRUE(rest.scales.empty());
  std::mt19937 rng(3);
  RawPoseKeys bad = random_keys(rng, s, 4, false);
  bad.keys[2].pose = Pose(1);
  EXPECT_THROW(PoseKeysBuilder{}(s, bad), std::invalid_argument);
  bad = random_keys(rng, s, 4, false);
  bad.keys[2].time = -1.0;
  EXPECT_THROW(PoseKeysBuilder{}(s, bad), std::invalid_argument);
  // A pose of the wrong size is refused by the job.
  const PoseKeysAnimation a = PoseKeysBuilder{}(s, random_keys(rng, s, 4, false));
  Pose wrong(3);
  EXPECT_FALSE((PoseKeysSamplingJob{&a, 0.5, &wrong}.run()));
}

}  // namespace
}  // namespace marionette
