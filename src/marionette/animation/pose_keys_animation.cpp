#include "marionette/animation/pose_keys_animation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "marionette/math/slerp.hpp"

namespace marionette {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::Vector4d;
using Arc = PoseKeysAnimation::Arc;
using JointCurve = PoseKeysAnimation::JointCurve;

// Rotation vector (axis times angle, radians) of the shortest rotation q describes.
Vector3d log_rotation(Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();
  return (2.0 * std::atan2(s, q.w()) / s) * q.vec();
}

// The unit quaternion turning by rotation vector v; for |v| up to 2 pi it is the arc from the identity that
// slerp_along follows, whichever hemisphere it ends in.
Quaterniond exp_rotation(const Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return Quaterniond(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
  return Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

// The great-circle arc from a to b as given, without flipping b: the Bezier control points of a fast turn lie
// more than 90 degrees apart on the sphere, and the curve must pass through them the way they lie.
Arc arc_along(const Quaterniond& a, const Quaterniond& b) {
  const double angle = 2.0 * std::atan2((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
  return {angle, std::sin(angle)};
}

Quaterniond slerp_along(const Quaterniond& a, const Quaterniond& b, const Arc& arc, double t) {
  if (arc.sin < 1e-9) return Quaterniond(((1.0 - t) * a.coeffs() + t * b.coeffs()).normalized());
  return Quaterniond((std::sin((1.0 - t) * arc.angle) / arc.sin) * a.coeffs() +
                     (std::sin(t * arc.angle) / arc.sin) * b.coeffs());
}

Quaterniond slerp_along(const Quaterniond& a, const Quaterniond& b, double t) {
  return slerp_along(a, b, arc_along(a, b), t);
}

// glTF's cubic Hermite form: values v0, v1 and velocities m0, m1 over a span of `span` seconds, and its
// derivative with respect to u.
template <class V>
V hermite(const V& v0, const V& m0, const V& v1, const V& m1, double u, double span) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * v0 + (u3 - 2 * u2 + u) * span * m0 + (-2 * u3 + 3 * u2) * v1 + (u3 - u2) * span * m1;
}
template <class V>
V hermite_derivative(const V& v0, const V& m0, const V& v1, const V& m1, double u, double span) {
  const double u2 = u * u;
  return (6 * u2 - 6 * u) * v0 + (3 * u2 - 4 * u + 1) * span * m0 + (-6 * u2 + 6 * u) * v1 +
         (3 * u2 - 2 * u) * span * m1;
}

// Ease as a remapping of the segment's parameter: slope 0 at an eased end, 1 elsewhere, so that an end
// without ease keeps the velocity the tangents give it.
double ease(double u, bool ease_start, bool ease_end) {
  return hermite(0.0, ease_start ? 0.0 : 1.0, 1.0, ease_end ? 0.0 : 1.0, u, 1.0);
}
double ease_slope(double u, bool ease_start, bool ease_end) {
  return hermite_derivative(0.0, ease_start ? 0.0 : 1.0, 1.0, ease_end ? 0.0 : 1.0, u, 1.0);
}

// A quaternion's coefficients moving along a curve, with their derivative by the curve's parameter.
struct Moving {
  Vector4d value, rate;
};

Moving normalized(const Moving& m) {
  const double norm = m.value.norm();
  const Vector4d unit = m.value / norm;
  return {unit, (m.rate - unit * unit.dot(m.rate)) / norm};
}

// slerp_along(a, b, t) and its derivative when a, b and t all move (dt = 1 per unit of the parameter):
// w0 = sin((1 - t) angle) / sin(angle), w1 = sin(t angle) / sin(angle), with angle = 2 atan2(|a - b|, |a + b|).
Moving slerp_along(const Moving& a, const Moving& b, double t) {
  const Vector4d difference = a.value - b.value, sum = a.value + b.value;
  const double d = difference.norm(), s = sum.norm();
  const double angle = 2.0 * std::atan2(d, s);
  const double sin_angle = std::sin(angle);
  if (sin_angle < 1e-9)
    return normalized({(1.0 - t) * a.value + t * b.value, (b.value - a.value) + (1.0 - t) * a.rate + t * b.rate});
  const double d_rate = difference.dot(a.rate - b.rate) / d, s_rate = sum.dot(a.rate + b.rate) / s;
  const double angle_rate = 2.0 * (s * d_rate - d * s_rate) / (d * d + s * s);
  const double x = (1.0 - t) * angle, y = t * angle;
  const double x_rate = -angle + (1.0 - t) * angle_rate, y_rate = angle + t * angle_rate;
  const double w0 = std::sin(x) / sin_angle, w1 = std::sin(y) / sin_angle;
  const double sin_rate = std::cos(angle) * angle_rate;
  const double w0_rate = (std::cos(x) * x_rate - w0 * sin_rate) / sin_angle;
  const double w1_rate = (std::cos(y) * y_rate - w1 * sin_rate) / sin_angle;
  return {w0 * a.value + w1 * b.value, w0_rate * a.value + w0 * a.rate + w1_rate * b.value + w1 * b.rate};
}

// The cubic Bezier on the sphere through De Casteljau's slerps.
Quaterniond bezier_rotation(const JointCurve& c, double u) {
  const Quaterniond p01 = slerp_along(c.rotations[0], c.rotations[1], c.arcs[0], u);
  const Quaterniond p12 = slerp_along(c.rotations[1], c.rotations[2], c.arcs[1], u);
  const Quaterniond p23 = slerp_along(c.rotations[2], c.rotations[3], c.arcs[2], u);
  const Quaterniond p012 = slerp_along(p01, p12, u), p123 = slerp_along(p12, p23, u);
  return slerp_along(p012, p123, u).normalized();
}

// The same curve with its derivative by u, through the same recursion.
Moving moving_bezier_rotation(const JointCurve& c, double u) {
  const auto fixed = [](const Quaterniond& q) { return Moving{q.coeffs(), Vector4d::Zero()}; };
  const Moving p01 = slerp_along(fixed(c.rotations[0]), fixed(c.rotations[1]), u);
  const Moving p12 = slerp_along(fixed(c.rotations[1]), fixed(c.rotations[2]), u);
  const Moving p23 = slerp_along(fixed(c.rotations[2]), fixed(c.rotations[3]), u);
  return normalized(slerp_along(slerp_along(p01, p12, u), slerp_along(p12, p23, u), u));
}

// The automatic velocity at a key from the slopes of its two segments (see RawPoseKeys).
Vector3d key_velocity(const std::optional<Vector3d>& slope_in, KeyInterpolation in,
                      const std::optional<Vector3d>& slope_out, KeyInterpolation out, double span_in, double span_out) {
  if (slope_in && slope_out && in == KeyInterpolation::Spline && out == KeyInterpolation::Spline) {
    Vector3d v = (span_out * *slope_in + span_in * *slope_out) / (span_in + span_out);
    // Fritsch and Carlson's limit, per component, so that the curve does not overshoot a key it comes to a
    // hold at or turns back from: zero where the two slopes disagree in sign, at most three times the smaller.
    for (int c = 0; c < 3; ++c) {
      const double a = (*slope_in)[c], b = (*slope_out)[c];
      const double limit = 3.0 * std::min(std::abs(a), std::abs(b));
      v[c] = a * b <= 0.0 ? 0.0 : std::clamp(v[c], -limit, limit);
    }
    return v;
  }
  if (slope_in && in == KeyInterpolation::Linear && out == KeyInterpolation::Spline) return *slope_in;
  if (slope_out && out == KeyInterpolation::Linear && in == KeyInterpolation::Spline) return *slope_out;
  return Vector3d::Zero();
}

// One key as the sequence sees it: looping repeats the keys every cycle, each repetition `length` later.
struct KeyAt {
  const PoseKey* key = nullptr;
  double time = 0.0;
};

// The keys of one cycle, and the neighbours of any key in it.
class KeySequence {
 public:
  explicit KeySequence(const RawPoseKeys& keys) : keys_(&keys), cycle_(keys.duration()) {
    count_ = static_cast<int>(keys.keys.size());
    looping_ = keys.loop && cycle_ > 0.0 && count_ > 1;
    // A key at first + length is the first key again.
    if (looping_)
      while (count_ > 1 && keys.keys[count_ - 1].time >= keys.keys.front().time + cycle_ - kSameKeyTime) --count_;
    looping_ = looping_ && count_ > 1;
  }

  bool looping() const { return looping_; }
  int count() const { return count_; }
  double cycle() const { return cycle_; }

  // Key i of the endless sequence; without looping only 0 <= i < count().
  std::optional<KeyAt> at(int i) const {
    if (!looping_) {
      if (i < 0 || i >= count_) return std::nullopt;
      return KeyAt{&keys_->keys[i], keys_->keys[i].time};
    }
    const int cycle = i >= 0 ? i / count_ : -((-i + count_ - 1) / count_);
    const int index = i - cycle * count_;
    return KeyAt{&keys_->keys[index], keys_->keys[index].time + cycle * cycle_};
  }

 private:
  const RawPoseKeys* keys_;
  double cycle_;
  int count_ = 0;
  bool looping_ = false;
};

// Translation and rotation velocities (per second; rotations as angular velocity in the joint's own frame)
// of joint j at key i of the sequence.
struct Velocity {
  Vector3d linear, angular;
};
Velocity velocity_at(const KeySequence& sequence, int i, int j) {
  const std::optional<KeyAt> prev = sequence.at(i - 1), cur = sequence.at(i), next = sequence.at(i + 1);
  std::optional<Vector3d> linear_in, linear_out, angular_in, angular_out;
  double span_in = 0.0, span_out = 0.0;
  const Pose& p = cur->key->pose;
  if (prev && cur->time - prev->time > 0.0) {
    span_in = cur->time - prev->time;
    const Pose& q = prev->key->pose;
    linear_in = (p.translations[j] - q.translations[j]) / span_in;
    angular_in = log_rotation(q.rotations[j].conjugate() * p.rotations[j]) / span_in;
  }
  if (next && next->time - cur->time > 0.0) {
    span_out = next->time - cur->time;
    const Pose& q = next->key->pose;
    linear_out = (q.translations[j] - p.translations[j]) / span_out;
    angular_out = log_rotation(p.rotations[j].conjugate() * q.rotations[j]) / span_out;
  }
  const KeyInterpolation in = prev ? prev->key->interpolation : KeyInterpolation::Step;
  const KeyInterpolation out = next ? cur->key->interpolation : KeyInterpolation::Step;
  return {key_velocity(linear_in, in, linear_out, out, span_in, span_out),
          key_velocity(angular_in, in, angular_out, out, span_in, span_out)};
}

// The segment a time falls in (its index, or -1 before the first key) and the time in the segment table's
// frame. After: the segment with start <= t < next start; Before: start < t <= next start.
std::pair<int, double> locate(const PoseKeysAnimation& a, double time, SampleSide side) {
  double t = std::isfinite(time) ? time : 0.0;
  const double first = a.start_time();
  if (a.looping()) {
    t = std::fmod(t - first, a.cycle());
    if (t < 0.0) t += a.cycle();
    t += first;
  }
  using Segment = PoseKeysAnimation::Segment;
  const std::span<const Segment> segments = a.segments();
  const auto next = side == SampleSide::After
                        ? std::upper_bound(segments.begin(), segments.end(), t,
                                           [](double v, const Segment& s) { return v < s.start; })
                        : std::lower_bound(segments.begin(), segments.end(), t,
                                           [](const Segment& s, double v) { return s.start < v; });
  const int index = static_cast<int>(next - segments.begin()) - 1;
  // Looping, the time just before the first key's is the end of the last segment.
  if (index < 0 && a.looping()) return {a.segment_count() - 1, t + a.cycle()};
  return {index, t};
}

}  // namespace

PoseKeysAnimation PoseKeysBuilder::operator()(const Skeleton& skeleton, const RawPoseKeys& raw) const {
  const int n = skeleton.joint_count();
  for (std::size_t k = 0; k < raw.keys.size(); ++k) {
    const Pose& p = raw.keys[k].pose;
    if (p.joint_count() != n || static_cast<int>(p.translations.size()) != n)
      throw std::invalid_argument(
          fmt::format("key {}: a pose of {} joints, the skeleton has {}", k, p.joint_count(), n));
    if (k > 0 && !(raw.keys[k].time >= raw.keys[k - 1].time))
      throw std::invalid_argument(fmt::format("key {}: time {} is not after the previous key's", k, raw.keys[k].time));
  }
  PoseKeysAnimation out;
  out.rest_ = rest_pose(skeleton);
  const KeySequence sequence(raw);
  out.looping_ = sequence.looping();
  out.cycle_ = sequence.cycle();
  const int count = sequence.count();
  // The automatic velocities, once per key and joint (a looping clip's last segment ends at the first key
  // one cycle on).
  const int velocity_keys = count + (sequence.looping() ? 1 : 0);
  std::vector<Velocity> velocities;
  for (int i = 0; i < velocity_keys; ++i)
    for (int j = 0; j < n; ++j) velocities.push_back(velocity_at(sequence, i, j));
  out.segments_.resize(static_cast<std::size_t>(count));
  out.curves_.resize(static_cast<std::size_t>(count) * n);
  for (int s = 0; s < count; ++s) {
    const KeyAt a = *sequence.at(s);
    const std::optional<KeyAt> b = sequence.at(s + 1);
    PoseKeysAnimation::Segment& segment = out.segments_[s];
    segment.start = a.time;
    segment.span = b && b->time - a.time > 0.0 ? b->time - a.time : 0.0;
    // A segment of no length holds its first key.
    segment.interpolation = segment.span > 0.0 ? a.key->interpolation : KeyInterpolation::Step;
    segment.ease_start = a.key->ease_out;
    segment.ease_end = b && b->key->ease_in;
    for (int j = 0; j < n; ++j) {
      JointCurve& c = out.curves_[static_cast<std::size_t>(s) * n + j];
      c.rotations[0] = a.key->pose.rotations[j];
      c.translations[0] = a.key->pose.translations[j];
      if (segment.interpolation == KeyInterpolation::Step) continue;
      Quaterniond end = b->key->pose.rotations[j];
      c.translations[1] = b->key->pose.translations[j];
      c.rotations[3] = end;
      if (segment.interpolation == KeyInterpolation::Linear) continue;
      const Velocity& va = velocities[static_cast<std::size_t>(s) * n + j];
      const Velocity& vb = velocities[static_cast<std::size_t>(s + 1) * n + j];
      // Its angular velocity at the ends is 3 log(c0^-1 c1) / span, which is how the inner control points are
      // placed.
      if (c.rotations[0].dot(end) < 0.0) end.coeffs() = -end.coeffs();
      c.rotations[1] = c.rotations[0] * exp_rotation(va.angular * (segment.span / 3.0));
      c.rotations[2] = end * exp_rotation(vb.angular * (-segment.span / 3.0));
      c.rotations[3] = end;
      for (int k = 0; k < 3; ++k) c.arcs[k] = arc_along(c.rotations[k], c.rotations[k + 1]);
      c.velocities[0] = va.linear;
      c.velocities[1] = vb.linear;
    }
  }
  return out;
}

bool PoseKeysSamplingJob::validate() const {
  if (animation == nullptr || output == nullptr) return false;
  const int n = animation->joint_count();
  return output->joint_count() == n && static_cast<int>(output->translations.size()) == n;
}

bool PoseKeysSamplingJob::run() const {
  if (!validate()) return false;
  const PoseKeysAnimation& a = *animation;
  const int n = a.joint_count();
  Pose& out = *output;
  if (velocity != nullptr) {
    velocity->rotations.assign(n, Vector4d::Zero());
    velocity->translations.assign(n, Vector3d::Zero());
  }
  if (a.empty()) {
    out = a.rest();
    return true;
  }
  out.scales = a.rest().scales;
  const auto [index, t] = locate(a, time, SampleSide::After);
  const PoseKeysAnimation::Segment& segment = a.segment(std::max(index, 0));
  if (index < 0 || segment.interpolation == KeyInterpolation::Step) {  // before the first key, or a hold
    for (int j = 0; j < n; ++j) {
      out.rotations[j] = a.curve(std::max(index, 0), j).rotations[0];
      out.translations[j] = a.curve(std::max(index, 0), j).translations[0];
    }
  } else {
    const double u =
        ease(std::clamp((t - segment.start) / segment.span, 0.0, 1.0), segment.ease_start, segment.ease_end);
    for (int j = 0; j < n; ++j) {
      const JointCurve& c = a.curve(index, j);
      if (segment.interpolation == KeyInterpolation::Linear) {
        out.rotations[j] = slerp_shortest(c.rotations[0], c.rotations[3], u);
        out.translations[j] = (1.0 - u) * c.translations[0] + u * c.translations[1];
      } else {
        out.rotations[j] = bezier_rotation(c, u);
        out.translations[j] =
            hermite(c.translations[0], c.velocities[0], c.translations[1], c.velocities[1], u, segment.span);
      }
    }
  }
  if (velocity == nullptr) return true;
  const auto [rate_index, rate_t] = side == SampleSide::After ? std::pair{index, t} : locate(a, time, side);
  if (rate_index < 0) return true;
  const PoseKeysAnimation::Segment& moving = a.segment(rate_index);
  if (moving.interpolation == KeyInterpolation::Step) return true;
  const double x = std::clamp((rate_t - moving.start) / moving.span, 0.0, 1.0);
  const double u = ease(x, moving.ease_start, moving.ease_end);
  const double u_per_second = ease_slope(x, moving.ease_start, moving.ease_end) / moving.span;
  for (int j = 0; j < n; ++j) {
    const JointCurve& c = a.curve(rate_index, j);
    Moving rotation;
    if (moving.interpolation == KeyInterpolation::Linear) {
      Quaterniond end = c.rotations[3];
      if (c.rotations[0].dot(end) < 0.0) end.coeffs() = -end.coeffs();
      rotation = normalized(
          slerp_along(Moving{c.rotations[0].coeffs(), Vector4d::Zero()}, Moving{end.coeffs(), Vector4d::Zero()}, u));
      velocity->translations[j] = (c.translations[1] - c.translations[0]) * u_per_second;
    } else {
      rotation = moving_bezier_rotation(c, u);
      velocity->translations[j] =
          hermite_derivative(c.translations[0], c.velocities[0], c.translations[1], c.velocities[1], u, moving.span) *
          u_per_second;
    }
    // The derivative of the rotation as written (the side before a key ends the previous segment, which may
    // reach the key in the other hemisphere).
    const double sign = rotation.value.dot(out.rotations[j].coeffs()) < 0.0 ? -1.0 : 1.0;
    velocity->rotations[j] = sign * u_per_second * rotation.rate;
  }
  return true;
}

}  // namespace marionette
