#include "marionette/capture/limb_depth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace marionette {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

Eigen::Vector3d unit(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  const double n = v.norm();
  return n > 1e-12 ? Eigen::Vector3d(v / n) : fallback;
}

// A segment of `length` from `parent` to the joint seen along `child_ray`, the parent seen along `parent_ray`:
// the two pixels' offset at the parent's depth across the image (scaled orthography), and the depth that
// length leaves, towards the camera and away (the same twice where the offset is as long as the bone or
// longer: the segment then lies across the image).
std::array<Eigen::Vector3d, 2> segment_readings(const Eigen::Vector3d& parent, const Eigen::Vector3d& parent_ray,
                                                const Eigen::Vector3d& child_ray, double length) {
  const double depth = parent.z();
  Eigen::Vector3d across = child_ray * (depth / child_ray.z()) - parent_ray * (depth / parent_ray.z());
  across.z() = 0.0;
  const double seen = across.norm();
  if (seen >= length) {
    const Eigen::Vector3d p = parent + length * unit(across, Eigen::Vector3d::UnitY());
    return {p, p};
  }
  const double z = std::sqrt(length * length - seen * seen);
  return {parent + across - Eigen::Vector3d(0.0, 0.0, z), parent + across + Eigen::Vector3d(0.0, 0.0, z)};
}

double unary_cost(const LimbView& view, const LimbReading& reading, double scale, const LimbDepthOptions& o) {
  double cost = 0.0;
  if (o.estimate) {
    const double sigma = o.estimate_sigma * scale;
    const double first = (reading[0].z() - view.root.z()) - (view.estimate[1].z() - view.estimate[0].z());
    const double second = (reading[1].z() - reading[0].z()) - (view.estimate[2].z() - view.estimate[1].z());
    cost += 0.5 * (first * first + second * second) / (sigma * sigma);
  }
  if (o.anatomy) {
    const Eigen::Vector3d up = view.torso.col(1), forward = view.torso.col(2);
    const Eigen::Vector3d u = unit(reading[0] - view.root, -up);
    const Eigen::Vector3d v = unit(reading[1] - reading[0], u);
    const Eigen::Vector3d bend = v - v.dot(u) * u;  // the end joint's way off the upper bone's line
    // The body's front carried by the upper bone's swing from hanging: a knee flexes away from it, an elbow
    // towards it. Overhead the swing is ill-defined, so the term fades out as the bone rises above level.
    const Eigen::Vector3d front = Eigen::Quaterniond::FromTwoVectors(-up, u) * forward;
    const double excess = (view.leg ? bend.dot(front) : -bend.dot(front)) - o.hinge_tolerance;
    const double weight = std::clamp(0.5 - u.dot(up), 0.0, 1.0);
    if (excess > 0.0) cost += 0.5 * weight * (excess / o.hinge_sigma) * (excess / o.hinge_sigma);
  }
  return cost;
}

double transition_cost(const LimbView& before, const LimbReading& a, const LimbView& after, const LimbReading& b,
                       double seconds, double scale, const LimbDepthOptions& o) {
  const double sigma = o.speed_sigma * scale * seconds;
  double squared = 0.0;
  for (int j = 0; j < 2; ++j) squared += ((b[j] - after.root) - (a[j] - before.root)).squaredNorm();
  return 0.5 * squared / (sigma * sigma);
}

int depth_sign(double dz) { return dz > 0.0 ? 1 : -1; }

// One run of present frames, limb by limb: the readings, their costs and the Viterbi.
void resolve_run(std::span<const std::optional<LimbDepthFrame>> frames, double scale, const LimbDepthOptions& o,
                 std::span<std::optional<LimbDepthChoice>> out) {
  const std::size_t n = frames.size();
  using Costs = std::array<double, kLimbReadingCount>;
  std::vector<std::array<LimbReading, kLimbReadingCount>> readings(n);
  std::vector<Costs> best(n);                               // the least cost of the run up to each reading
  std::vector<std::array<int, kLimbReadingCount>> from(n);  // the reading before it on that path
  for (std::size_t f = 0; f < n; ++f) out[f].emplace();
  for (std::size_t l = 0; l < kDepthLimbCount; ++l) {
    for (std::size_t f = 0; f < n; ++f) {
      const LimbView& view = frames[f]->limbs[l];
      readings[f] = limb_readings(view);
      const double seconds = f > 0 ? std::max(frames[f]->time - frames[f - 1]->time, 1e-3) : 0.0;
      for (int b = 0; b < kLimbReadingCount; ++b) {
        double least = 0.0;
        from[f][b] = 0;
        if (f > 0) {
          least = kInfinity;
          for (int a = 0; a < kLimbReadingCount; ++a) {
            const double step = o.continuity ? transition_cost(frames[f - 1]->limbs[l], readings[f - 1][a], view,
                                                               readings[f][b], seconds, scale, o)
                                             : 0.0;
            if (best[f - 1][a] + step < least) {
              least = best[f - 1][a] + step;
              from[f][b] = a;
            }
          }
        }
        best[f][b] = least + unary_cost(view, readings[f][b], scale, o);
      }
    }
    int k = static_cast<int>(std::min_element(best[n - 1].begin(), best[n - 1].end()) - best[n - 1].begin());
    for (std::size_t f = n; f-- > 0;) {
      LimbDepthChoice& c = *out[f];
      const LimbView& view = frames[f]->limbs[l];
      const LimbReading& r = readings[f][k];
      c.readings[l] = k;
      c.joints[l] = r;
      // A segment's sign is a choice only where its two readings differ (the other reading flips that bit).
      const LimbReading& other_middle = readings[f][k ^ 1];
      const LimbReading& other_end = readings[f][k ^ 2];
      c.signs[l][0] = (other_middle[0] - r[0]).squaredNorm() > 0.0 ? depth_sign(r[0].z() - view.root.z()) : 0;
      c.signs[l][1] = (other_end[1] - r[1]).squaredNorm() > 0.0 ? depth_sign(r[1].z() - r[0].z()) : 0;
      k = from[f][k];
    }
  }
}

}  // namespace

std::array<LimbReading, kLimbReadingCount> limb_readings(const LimbView& view) {
  std::array<LimbReading, kLimbReadingCount> out;
  const std::array<Eigen::Vector3d, 2> middle =
      segment_readings(view.root, view.rays[0], view.rays[1], view.lengths[0]);
  for (int m = 0; m < 2; ++m) {
    const std::array<Eigen::Vector3d, 2> end = segment_readings(middle[m], view.rays[1], view.rays[2], view.lengths[1]);
    for (int e = 0; e < 2; ++e) out[static_cast<std::size_t>(m | (e << 1))] = {middle[m], end[e]};
  }
  return out;
}

std::vector<std::optional<LimbDepthChoice>> resolve_limb_depths(std::span<const std::optional<LimbDepthFrame>> frames,
                                                                double scale, const LimbDepthOptions& options) {
  std::vector<std::optional<LimbDepthChoice>> out(frames.size());
  for (std::size_t begin = 0; begin < frames.size();) {
    if (!frames[begin]) {
      ++begin;
      continue;
    }
    std::size_t end = begin;
    while (end < frames.size() && frames[end]) ++end;
    resolve_run(frames.subspan(begin, end - begin), scale, options, std::span(out).subspan(begin, end - begin));
    begin = end;
  }
  return out;
}

LandmarkFrame mirrored_landmarks(const LandmarkFrame& frame) {
  LandmarkFrame out = frame;
  for (std::size_t i = 0; i < kBodyLandmarkCount; ++i) {
    const auto other = static_cast<std::size_t>(other_side(static_cast<BodyLandmark>(i)));
    out.image[i] = frame.image[other];
    if (out.world) (*out.world)[i] = (*frame.world)[other];
  }
  for (ImageLandmark& l : out.image) l.z = -l.z;
  if (out.world)
    for (Eigen::Vector3f& p : *out.world) p.z() = -p.z();
  return out;
}

std::vector<char> mirrored_frames(const LandmarkSequence& landmarks, const BodyFacingOptions& options) {
  using L = BodyLandmark;
  constexpr std::array<L, 12> limbs = {L::left_shoulder, L::right_shoulder, L::left_elbow, L::right_elbow,
                                       L::left_wrist,    L::right_wrist,    L::left_hip,   L::right_hip,
                                       L::left_knee,     L::right_knee,     L::left_ankle, L::right_ankle};
  const auto pixel = [](const LandmarkFrame& f, L l) {
    const ImageLandmark& p = f.image[static_cast<std::size_t>(l)];
    return Eigen::Vector2d(p.x, p.y);
  };
  const std::size_t n = landmarks.frames.size();
  std::vector<char> out(n, 0);
  std::vector<std::array<double, 2>> cost(n);
  std::vector<std::array<int, 2>> back(n);
  for (std::size_t f = 0; f < n; ++f) {
    const auto& frame = landmarks.frames[f];
    if (!frame) continue;
    const bool start = f == 0 || !landmarks.frames[f - 1];
    const double torso = ((pixel(*frame, L::left_shoulder) + pixel(*frame, L::right_shoulder)) -
                          (pixel(*frame, L::left_hip) + pixel(*frame, L::right_hip)))
                             .norm() /
                         2.0;
    for (int b = 0; b < 2; ++b) {
      cost[f][b] = b == 1 ? options.mirror_cost : 0.0;
      back[f][b] = 0;
      if (start) continue;
      const LandmarkFrame& before = *landmarks.frames[f - 1];
      const double sigma =
          std::max(options.jump_sigma * torso * 30.0 * std::max(frame->time - before.time, 1e-3), 1e-6);
      double best = kInfinity;
      for (int a = 0; a < 2; ++a) {
        double jump = 0.0;
        for (L l : limbs)
          jump += (pixel(*frame, b == 1 ? other_side(l) : l) - pixel(before, a == 1 ? other_side(l) : l)).squaredNorm();
        const double v = cost[f - 1][a] + 0.5 * jump / (sigma * sigma);
        if (v < best) {
          best = v;
          back[f][b] = a;
        }
      }
      cost[f][b] += best;
    }
    const bool end = f + 1 == n || !landmarks.frames[f + 1];
    if (!end) continue;
    int s = cost[f][1] < cost[f][0] ? 1 : 0;
    for (std::size_t g = f + 1; g-- > 0;) {
      out[g] = static_cast<char>(s);
      if (g == 0 || !landmarks.frames[g - 1]) break;
      s = back[g][s];
    }
  }
  return out;
}

}  // namespace marionette
