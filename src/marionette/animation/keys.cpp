#include "marionette/animation/keys.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "marionette/math/slerp.hpp"
#include "marionette/math/transform.hpp"

namespace marionette {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kSameTime = 1e-6;  // seconds: keys closer than this are at one time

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

// Slerp along the great circle from a to b as given, without flipping b: the Bezier control points of a fast
// turn lie more than 90 degrees apart on the sphere, and the curve must pass through them the way they lie.
Quaterniond slerp_along(const Quaterniond& a, const Quaterniond& b, double t) {
  const double angle = 2.0 * std::atan2((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
  const double s = std::sin(angle);
  if (s < 1e-9) return Quaterniond(((1.0 - t) * a.coeffs() + t * b.coeffs()).normalized());
  return Quaterniond((std::sin((1.0 - t) * angle) / s) * a.coeffs() + (std::sin(t * angle) / s) * b.coeffs());
}

// glTF's cubic Hermite form: values v0, v1 and velocities m0, m1 over a span of `span` seconds.
template <class V>
V hermite(const V& v0, const V& m0, const V& v1, const V& m1, double u, double span) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * v0 + (u3 - 2 * u2 + u) * span * m0 + (-2 * u3 + 3 * u2) * v1 +
         (u3 - u2) * span * m1;
}

// Ease as a remapping of the segment's parameter: slope 0 at an eased end, 1 elsewhere, so that an end
// without ease keeps the velocity the tangents give it.
double ease(double u, bool ease_start, bool ease_end) {
  return hermite(0.0, ease_start ? 0.0 : 1.0, 1.0, ease_end ? 0.0 : 1.0, u, 1.0);
}

// One key as the sequence sees it: looping repeats the keys every cycle, each repetition `length` later.
struct KeyAt {
  const PoseKey* key = nullptr;
  double time = 0.0;
};

// The keys of one cycle, and the neighbours of any key in it.
class KeySequence {
 public:
  explicit KeySequence(const KeyedClip& clip) : clip_(&clip), cycle_(clip.duration()) {
    count_ = static_cast<int>(clip.keys.size());
    looping_ = clip.loop && cycle_ > 0.0 && count_ > 1;
    // A key at first + length is the first key again.
    if (looping_)
      while (count_ > 1 && clip.keys[count_ - 1].time >= clip.keys.front().time + cycle_ - kSameTime) --count_;
    looping_ = looping_ && count_ > 1;
  }

  bool looping() const { return looping_; }
  int count() const { return count_; }

  // Key i of the endless sequence; without looping only 0 <= i < count().
  std::optional<KeyAt> at(int i) const {
    if (!looping_) {
      if (i < 0 || i >= count_) return std::nullopt;
      return KeyAt{&clip_->keys[i], clip_->keys[i].time};
    }
    const int cycle = i >= 0 ? i / count_ : -((-i + count_ - 1) / count_);
    const int index = i - cycle * count_;
    return KeyAt{&clip_->keys[index], clip_->keys[index].time + cycle * cycle_};
  }

  // The segment holding `time`: the index of the key it starts at (-1 before the first key without looping,
  // count() - 1 from the last key on) and the time in the sequence's frame.
  std::pair<int, double> segment(double time) const {
    const auto& keys = clip_->keys;
    double t = std::isfinite(time) ? time : 0.0;
    if (looping_) {
      t = std::fmod(t - keys.front().time, cycle_);
      if (t < 0.0) t += cycle_;
      t += keys.front().time;
    }
    const auto end = keys.begin() + count_;
    const auto it = std::upper_bound(keys.begin(), end, t, [](double v, const PoseKey& k) { return v < k.time; });
    return {static_cast<int>(it - keys.begin()) - 1, t};
  }

 private:
  const KeyedClip* clip_;
  double cycle_;
  int count_ = 0;
  bool looping_ = false;
};

// The automatic velocity at a key from the slopes of its two segments (see KeyedClip).
Vector3d key_velocity(const std::optional<Vector3d>& slope_in, KeyInterpolation in,
                      const std::optional<Vector3d>& slope_out, KeyInterpolation out, double span_in,
                      double span_out) {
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

// Cubic Bezier on the sphere through De Casteljau's slerps: its angular velocity at the ends is
// 3 log(c0^-1 c1) / span, which is how the inner control points are placed.
Quaterniond spline_rotation(const Quaterniond& a, const Vector3d& velocity_a, Quaterniond b,
                            const Vector3d& velocity_b, double span, double u) {
  if (a.dot(b) < 0.0) b.coeffs() = -b.coeffs();
  const Quaterniond c1 = a * exp_rotation(velocity_a * (span / 3.0));
  const Quaterniond c2 = b * exp_rotation(velocity_b * (-span / 3.0));
  const Quaterniond p01 = slerp_along(a, c1, u), p12 = slerp_along(c1, c2, u), p23 = slerp_along(c2, b, u);
  const Quaterniond p012 = slerp_along(p01, p12, u), p123 = slerp_along(p12, p23, u);
  return slerp_along(p012, p123, u).normalized();
}

void copy_key_pose(const Skeleton& skeleton, const PoseKey& key, Pose& out) {
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    out.rotations[j] = key.pose.rotations[j];
    out.translations[j] = key.pose.translations[j];
  }
}

void set_rest_scales(const Skeleton& skeleton, Pose& out) {
  out.scales.clear();
  bool scaled = false;
  for (const Joint& joint : skeleton.joints()) scaled = scaled || joint.rest_scale != Vector3d::Ones();
  if (scaled)
    for (const Joint& joint : skeleton.joints()) out.scales.push_back(joint.rest_scale);
}

// Samples at 0, 1/fps, ... up to the last whole frame at or before `duration`, of a pose of `joints` joints.
int whole_frames(double duration, double fps, int joints) {
  const double frames = std::floor(duration * fps + 1e-6) + 1.0;
  if (!(fps > 0.0) || !(frames <= kMaxBakedSamples))
    throw std::invalid_argument(fmt::format("{} s at {} fps is more than {} samples", duration, fps, kMaxBakedSamples));
  if (frames * std::max(joints, 1) > kMaxBakedJointSamples)
    throw std::invalid_argument(fmt::format("{} s at {} fps of {} joints is more than {} joint samples", duration,
                                            fps, joints, kMaxBakedJointSamples));
  return static_cast<int>(frames);
}

// Degrees in (-180, 180] etc. nearest `reference`, one angle at a time: a whole turn about any one axis of an
// Euler triple leaves the rotation as it is.
Vector3d unwrap_degrees(Vector3d angles, const Vector3d& reference) {
  for (int k = 0; k < 3; ++k) angles[k] = unwrap_angle(angles[k], reference[k], 360.0);
  return angles;
}

// The Euler angles (degrees) of q in `order`, of the two solutions the one nearest `reference` when given.
Vector3d euler_degrees_near(const Quaterniond& q, EulerOrder order, const std::optional<Vector3d>& reference) {
  const Vector3d first = quaternion_to_euler(q, order) / kDegreesToRadians;
  if (!reference) return first;
  // The other solution of the same rotation: (a + 180, 180 - b, c + 180), or (a + 180, -b, c + 180) for
  // proper Euler orders.
  const Vector3d second(first[0] + 180.0, (order.is_proper() ? 0.0 : 180.0) - first[1], first[2] + 180.0);
  const Vector3d a = unwrap_degrees(first, *reference), b = unwrap_degrees(second, *reference);
  return (a - *reference).squaredNorm() <= (b - *reference).squaredNorm() ? a : b;
}

}  // namespace

std::string_view key_interpolation_name(KeyInterpolation interpolation) {
  switch (interpolation) {
    case KeyInterpolation::Step: return "step";
    case KeyInterpolation::Linear: return "linear";
    case KeyInterpolation::Spline: break;
  }
  return "spline";
}

std::optional<KeyInterpolation> parse_key_interpolation(std::string_view name) {
  for (KeyInterpolation i : {KeyInterpolation::Step, KeyInterpolation::Linear, KeyInterpolation::Spline})
    if (key_interpolation_name(i) == name) return i;
  return std::nullopt;
}

double KeyedClip::duration() const { return keys.empty() ? length : std::max(length, keys.back().time); }

std::string validate_keyed_clip(const KeyedClip& clip, int joint_count) {
  if (!(clip.length >= 0.0 && clip.length <= kMaxKeyTime))
    return fmt::format("length {} is not a number of seconds in [0, {}]", clip.length, kMaxKeyTime);
  if (!std::isfinite(clip.fps) || clip.fps <= 0.0 || clip.fps > kMaxFps)
    return fmt::format("fps {} is not a finite rate in (0, {}]", clip.fps, kMaxFps);
  for (std::size_t k = 0; k < clip.keys.size(); ++k) {
    const PoseKey& key = clip.keys[k];
    if (!(key.time >= 0.0 && key.time <= kMaxKeyTime))
      return fmt::format("key {}: time {} is not a number of seconds in [0, {}]", k, key.time, kMaxKeyTime);
    if (k > 0 && key.time < clip.keys[k - 1].time)
      return fmt::format("key {}: time {} is before the previous key's {}", k, key.time, clip.keys[k - 1].time);
    if (key.pose.joint_count() != joint_count || static_cast<int>(key.pose.translations.size()) != joint_count)
      return fmt::format("key {}: a pose of {} joints, the skeleton has {}", k, key.pose.joint_count(),
                         joint_count);
    for (int j = 0; j < joint_count; ++j) {
      const Quaterniond& q = key.pose.rotations[j];
      if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-6)
        return fmt::format("key {}: joint {}: the rotation is not a unit quaternion", k, j);
      if (!key.pose.translations[j].allFinite())
        return fmt::format("key {}: joint {}: the translation is not finite", k, j);
    }
  }
  return {};
}

void sort_keys(KeyedClip& clip) {
  std::stable_sort(clip.keys.begin(), clip.keys.end(),
                   [](const PoseKey& a, const PoseKey& b) { return a.time < b.time; });
}

int set_key(KeyedClip& clip, PoseKey key) {
  for (std::size_t k = 0; k < clip.keys.size(); ++k)
    if (std::abs(clip.keys[k].time - key.time) < kSameTime) {
      clip.keys[k] = std::move(key);
      return static_cast<int>(k);
    }
  const auto it = std::upper_bound(clip.keys.begin(), clip.keys.end(), key.time,
                                   [](double t, const PoseKey& k) { return t < k.time; });
  // The new key's iterator first: begin() taken before the insert would be stale after a reallocation.
  const auto inserted = clip.keys.insert(it, std::move(key));
  return static_cast<int>(inserted - clip.keys.begin());
}

int move_key(KeyedClip& clip, int index, double time) {
  if (index < 0 || index >= static_cast<int>(clip.keys.size())) return -1;
  PoseKey key = std::move(clip.keys[static_cast<std::size_t>(index)]);
  clip.keys.erase(clip.keys.begin() + index);
  key.time = std::isfinite(time) ? std::clamp(time, 0.0, kMaxKeyTime) : 0.0;
  // After any keys at that time already, so that moving a key onto another never swaps their order.
  const auto it = std::upper_bound(clip.keys.begin(), clip.keys.end(), key.time,
                                   [](double t, const PoseKey& k) { return t < k.time; });
  const auto inserted = clip.keys.insert(it, std::move(key));
  return static_cast<int>(inserted - clip.keys.begin());
}

bool KeyedSamplingJob::validate() const {
  if (skeleton == nullptr || clip == nullptr || output == nullptr) return false;
  const int n = skeleton->joint_count();
  return output->joint_count() == n && static_cast<int>(output->translations.size()) == n;
}

bool KeyedSamplingJob::run() const {
  if (!validate()) return false;
  Pose& out = *output;
  const std::vector<PoseKey>& keys = clip->keys;
  if (keys.empty()) {
    out = rest_pose(*skeleton);
    return true;
  }
  const KeySequence sequence(*clip);
  const auto [index, t] = sequence.segment(time);
  // Only the keys a sample reads (its segment's and their neighbours, for the velocities) are checked: a
  // check of every key would make sampling a clip quadratic in its keys.
  const int n = skeleton->joint_count();
  for (int i = index - 1; i <= index + 2; ++i)
    if (const std::optional<KeyAt> k = sequence.at(i);
        k && (k->key->pose.joint_count() != n || static_cast<int>(k->key->pose.translations.size()) != n))
      return false;
  set_rest_scales(*skeleton, out);
  const std::optional<KeyAt> a = sequence.at(index), b = sequence.at(index + 1);
  if (!a || !b || !(b->time - a->time > 0.0)) {  // before the first key or from the last key on: hold
    copy_key_pose(*skeleton, a ? *a->key : keys.front(), out);
    return true;
  }
  const double span = b->time - a->time;
  const double u = ease(std::clamp((t - a->time) / span, 0.0, 1.0), a->key->ease_out, b->key->ease_in);
  const Pose& pa = a->key->pose;
  const Pose& pb = b->key->pose;
  for (int j = 0; j < skeleton->joint_count(); ++j) {
    switch (a->key->interpolation) {
      case KeyInterpolation::Step:
        out.rotations[j] = pa.rotations[j];
        out.translations[j] = pa.translations[j];
        break;
      case KeyInterpolation::Linear:
        out.rotations[j] = slerp_shortest(pa.rotations[j], pb.rotations[j], u);
        out.translations[j] = (1.0 - u) * pa.translations[j] + u * pb.translations[j];
        break;
      case KeyInterpolation::Spline: {
        const Velocity va = velocity_at(sequence, index, j), vb = velocity_at(sequence, index + 1, j);
        out.rotations[j] = spline_rotation(pa.rotations[j], va.angular, pb.rotations[j], vb.angular, span, u);
        out.translations[j] = hermite(pa.translations[j], va.linear, pb.translations[j], vb.linear, u, span);
        break;
      }
    }
  }
  return true;
}

std::vector<double> channels_from_pose(const Skeleton& skeleton, const Pose& pose,
                                       std::span<const double> previous_row) {
  std::vector<double> row(static_cast<std::size_t>(skeleton.channel_count()), 0.0);
  const bool continuous = static_cast<int>(previous_row.size()) == skeleton.channel_count();
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joint(j);
    const auto first = static_cast<std::size_t>(skeleton.channel_offset(j));
    std::vector<std::size_t> rotation_slots;
    for (std::size_t c = 0; c < joint.channels.size(); ++c) {
      if (is_rotation(joint.channels[c]))
        rotation_slots.push_back(first + c);
      else
        row[first + c] = pose.translations[j][static_cast<int>(channel_axis(joint.channels[c]))];
    }
    if (rotation_slots.empty()) continue;
    const std::vector<Axis> axes = skeleton.rotation_axes(j);
    // Without a full Euler order: the order that starts with the joint's axes, the angles it has no channel
    // for left out.
    EulerOrder order = editing_order(skeleton, j);
    if (!skeleton.euler_order(j)) {
      const Axis a0 = axes[0];
      const Axis a1 = axes.size() > 1 && axes[1] != a0 ? axes[1] : static_cast<Axis>((static_cast<int>(a0) + 1) % 3);
      order.axes = {a0, a1, static_cast<Axis>(3 - static_cast<int>(a0) - static_cast<int>(a1))};
    }
    std::optional<Vector3d> reference;
    if (continuous) {
      Vector3d r = Vector3d::Zero();
      for (std::size_t k = 0; k < rotation_slots.size() && k < 3; ++k) r[static_cast<int>(k)] = previous_row[rotation_slots[k]];
      reference = r;
    }
    const Vector3d angles = euler_degrees_near(pose.rotations[j], order, reference);
    for (std::size_t k = 0; k < rotation_slots.size(); ++k)
      row[rotation_slots[k]] = k < 3 && (k == 0 || axes[k] == order.axes[k]) ? angles[static_cast<int>(k)] : 0.0;
  }
  return row;
}

Skeleton bvh_export_skeleton(const Skeleton& skeleton, const KeyedClip& clip) {
  using C = Channel;
  Skeleton out;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    Joint joint = skeleton.joint(j);
    bool moved = joint.parent < 0;
    for (const PoseKey& key : clip.keys)
      moved = moved || (key.pose.translations[j] - joint.offset).norm() > 1e-9 * (1.0 + joint.offset.norm());
    std::vector<Channel> rotations, positions;
    for (Channel c : joint.channels) (is_rotation(c) ? rotations : positions).push_back(c);
    if (!skeleton.euler_order(j)) {
      rotations.clear();
      for (Axis axis : editing_order(skeleton, j).axes)
        rotations.push_back(static_cast<Channel>(static_cast<int>(C::Xrotation) + static_cast<int>(axis)));
      joint.channels = positions;
      joint.channels.insert(joint.channels.end(), rotations.begin(), rotations.end());
    }
    if (moved && positions.size() != 3) {
      joint.channels = {C::Xposition, C::Yposition, C::Zposition};
      joint.channels.insert(joint.channels.end(), rotations.begin(), rotations.end());
    }
    joint.rest_rotation = Quaterniond::Identity();
    joint.rest_scale = Vector3d::Ones();
    out.add_joint(std::move(joint));
  }
  for (const EndSite& site : skeleton.end_sites()) out.add_end_site(site);
  return out;
}

ChannelClip keys_to_channel_clip(const Skeleton& skeleton, const KeyedClip& clip, const Skeleton& export_skeleton,
                                 double fps) {
  ChannelClip out;
  out.name = clip.name;
  out.frame_time = 1.0 / fps;
  out.channel_count = export_skeleton.channel_count();
  out.frame_count = whole_frames(clip.duration(), fps, skeleton.joint_count());
  out.values.reserve(static_cast<std::size_t>(out.frame_count) * static_cast<std::size_t>(out.channel_count));
  Pose pose(skeleton.joint_count());
  std::vector<double> previous;
  for (int f = 0; f < out.frame_count; ++f) {
    KeyedSamplingJob{&skeleton, &clip, f / fps, &pose}.run();
    std::vector<double> row = channels_from_pose(export_skeleton, pose, previous);
    out.values.insert(out.values.end(), row.begin(), row.end());
    previous = std::move(row);
  }
  return out;
}

KeyframeClip keys_to_keyframe_clip(const Skeleton& skeleton, const KeyedClip& clip, double fps,
                                   Interpolation interpolation) {
  const int n = skeleton.joint_count();
  KeyframeClip out;
  out.name = clip.name;
  out.duration = clip.duration();
  std::vector<double> times;
  const int frames = whole_frames(out.duration, fps, n);
  for (int f = 0; f < frames; ++f) times.push_back(f / fps);
  if (out.duration - times.back() > kSameTime) times.push_back(out.duration);
  out.joints.resize(static_cast<std::size_t>(n));
  for (JointTracks& tracks : out.joints) {
    tracks.translation = {interpolation, times, {}};
    tracks.rotation = {interpolation, times, {}};
  }
  Pose pose(n), behind(n), behind2(n), ahead(n), ahead2(n);
  const auto sample = [&](double t, Pose& p) { KeyedSamplingJob{&skeleton, &clip, t, &p}.run(); };
  // Velocities for the cubic form by one-sided second-order differences, so that a key where the velocity
  // jumps (a hold, a linear segment) keeps both of its sides.
  constexpr double h = 1e-4;
  const bool cubic = interpolation == Interpolation::CubicSpline;
  std::vector<Quaterniond> previous(static_cast<std::size_t>(n), Quaterniond::Identity());
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    sample(t, pose);
    if (cubic) {
      sample(t - h, behind), sample(t - 2 * h, behind2), sample(t + h, ahead), sample(t + 2 * h, ahead2);
    }
    for (int j = 0; j < n; ++j) {
      JointTracks& tracks = out.joints[static_cast<std::size_t>(j)];
      // One hemisphere along the track: glTF interpolates the coefficients as stored.
      Quaterniond q = pose.rotations[j];
      if (k > 0 && q.dot(previous[static_cast<std::size_t>(j)]) < 0.0) q.coeffs() = -q.coeffs();
      previous[static_cast<std::size_t>(j)] = q;
      if (!cubic) {
        tracks.rotation.values.push_back(q);
        tracks.translation.values.push_back(pose.translations[j]);
        continue;
      }
      const auto aligned = [&q](Quaterniond r) {
        if (r.dot(q) < 0.0) r.coeffs() = -r.coeffs();
        return r.coeffs();
      };
      const Eigen::Vector4d rot_in = (3 * q.coeffs() - 4 * aligned(behind.rotations[j]) + aligned(behind2.rotations[j])) / (2 * h);
      const Eigen::Vector4d rot_out = (-3 * q.coeffs() + 4 * aligned(ahead.rotations[j]) - aligned(ahead2.rotations[j])) / (2 * h);
      const Vector3d& p = pose.translations[j];
      const Vector3d move_in = (3 * p - 4 * behind.translations[j] + behind2.translations[j]) / (2 * h);
      const Vector3d move_out = (-3 * p + 4 * ahead.translations[j] - ahead2.translations[j]) / (2 * h);
      tracks.rotation.values.insert(tracks.rotation.values.end(), {Quaterniond(rot_in), q, Quaterniond(rot_out)});
      tracks.translation.values.insert(tracks.translation.values.end(), {move_in, p, move_out});
    }
  }
  return out;
}

KeyedClip keys_from_clip(const Skeleton& skeleton, const Clip& clip, double fps, bool loop) {
  KeyedClip out;
  out.name = clip.name();
  out.fps = fps;
  out.loop = loop;
  out.length = clip.duration();
  const ClipPlayer player(skeleton, clip);
  const int frames = whole_frames(out.length, fps, skeleton.joint_count());
  std::vector<double> times;
  for (int f = 0; f < frames; ++f) times.push_back(f / fps);
  if (out.length - times.back() > kSameTime) times.push_back(out.length);
  for (double t : times) {
    PoseKey key;
    key.time = t;
    key.pose = Pose(skeleton.joint_count());
    player.sample(t, WrapMode::Clamp, key.pose);
    key.pose.scales.clear();
    out.keys.push_back(std::move(key));
  }
  return out;
}

}  // namespace marionette
