// Building a motion-matching database: resampling, the ground frame, mirroring, contacts and features.
#include "marionette/motion_matching/motion_database.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "marionette/animation/bake.hpp"
#include "marionette/math/transform.hpp"
#include "marionette/motion_matching/mirror.hpp"
#include "marionette/retarget/retarget_clip.hpp"
#include "marionette/retarget/retarget_job.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// Smoothing of the ground frame (Gaussian, in seconds): the hips sway left and right and bob at the step
// frequency (about 2 Hz), which the root's trajectory should not.
constexpr double kPositionSmoothing = 0.15;
constexpr double kFacingSmoothing = 0.2;

bool same_rig(const Skeleton& a, const Skeleton& b) {
  if (a.joint_count() != b.joint_count()) return false;
  for (int j = 0; j < a.joint_count(); ++j)
    if (a.joint(j).name != b.joint(j).name || a.joint(j).parent != b.joint(j).parent) return false;
  return true;
}

// A Gaussian filter over a sequence, its weights renormalised at the ends.
template <typename T>
std::vector<T> smoothed(const std::vector<T>& values, double sigma_frames) {
  const int n = static_cast<int>(values.size());
  const int radius = static_cast<int>(std::ceil(3.0 * sigma_frames));
  std::vector<double> kernel(static_cast<std::size_t>(radius) + 1);
  for (int k = 0; k <= radius; ++k) kernel[k] = std::exp(-0.5 * k * k / (sigma_frames * sigma_frames));
  std::vector<T> out(values.size());
  for (int f = 0; f < n; ++f) {
    T sum = values[f] * kernel[0];
    double weight = kernel[0];
    for (int k = 1; k <= radius; ++k) {
      if (f - k >= 0) sum += values[f - k] * kernel[k], weight += kernel[k];
      if (f + k < n) sum += values[f + k] * kernel[k], weight += kernel[k];
    }
    out[f] = sum / weight;
  }
  return out;
}

// The rotation about +Y that turns +Z to `forward` (its ground part).
Quaterniond facing_rotation(const Vector3d& forward) {
  const double angle = std::atan2(forward.x(), forward.z());
  return Quaterniond(Eigen::AngleAxisd(angle, Vector3d::UnitY()));
}

// Centimetres per unit: the one of mm, cm, inch and m that puts the hips nearest a human's 95 cm.
double estimate_cm_per_unit(double hips_height) {
  constexpr std::array<double, 4> kUnits = {0.1, 1.0, 2.54, 100.0};
  double best = 1.0, best_distance = INFINITY;
  for (double unit : kUnits) {
    const double distance = std::abs(std::log(std::max(hips_height, 1e-9) * unit / 95.0));
    if (distance < best_distance) best = unit, best_distance = distance;
  }
  return best;
}

// One clip's frames in the world (up +Y), before they are put into the database.
struct WorldFrames {
  std::vector<Pose> poses;  // roots already turned to +Y up
};

struct Builder {
  const DatabaseBuildOptions& options;
  MotionDatabase& db;
  HumanoidReference reference;
  Quaterniond up_turn = Quaterniond::Identity();  // turns the clips' up onto +Y
  std::vector<int> roots;
  std::vector<Transform> model;
  std::optional<MirrorRig> mirror;
  std::vector<char> is_above_hips;               // the hips' ancestors
  Transform above_hips = Transform::Identity();  // their rest transforms, root to the hips' parent

  // The poses of `clip` at the database's rate, on the database's skeleton, up turned to +Y.
  WorldFrames sample(const DatabaseClip& clip, std::map<const Skeleton*, RetargetRig>& rigs,
                     std::map<const Skeleton*, std::pair<HumanoidMap, Pose>>& maps) {
    WorldFrames out;
    const Skeleton& skeleton = db.skeleton;
    if (clip.skeleton == &skeleton || same_rig(*clip.skeleton, skeleton)) {
      const int frames = baked_frame_count(clip.clip->duration(), options.fps);
      const ClipPlayer player(*clip.skeleton, *clip.clip);
      out.poses.assign(static_cast<std::size_t>(frames), Pose(skeleton.joint_count()));
      for (int f = 0; f < frames; ++f) {
        player.sample(f / options.fps, WrapMode::Clamp, out.poses[f]);
        out.poses[f].scales.clear();
      }
    } else {
      auto rig = rigs.find(clip.skeleton);
      if (rig == rigs.end()) {
        HumanoidReference source = find_humanoid_reference(*clip.skeleton, clip.clip, std::nullopt);
        const std::vector<HumanoidRole> missing = source.detection.map.missing_core_roles();
        if (!missing.empty())
          throw std::invalid_argument(
              fmt::format("{}: expected a humanoid skeleton, found no {}", clip.name, role_list(missing)));
        auto& kept = maps[clip.skeleton] = {source.detection.map, source.pose};
        rig = rigs.emplace(clip.skeleton, build_retarget_rig({clip.skeleton, &kept.first, &kept.second, nullptr},
                                                             {&skeleton, &db.map, &reference.pose, nullptr}))
                  .first;
      }
      RetargetedFrames frames = retarget_clip(rig->second, *clip.clip, {.fps = options.fps, .plant_feet = false});
      for (PoseKey& key : frames.keys.keys) out.poses.push_back(std::move(key.pose));
    }
    for (Pose& pose : out.poses)
      for (int r : roots) {
        pose.rotations[r] = up_turn * pose.rotations[r];
        pose.translations[r] = up_turn * pose.translations[r];
      }
    return out;
  }

  static std::string role_list(const std::vector<HumanoidRole>& roles) {
    std::string out;
    for (HumanoidRole role : roles) out += (out.empty() ? "" : ", ") + std::string(humanoid_role_name(role));
    return out;
  }

  // Appends a clip's frames (already in the world, +Y up) as one range.
  void add_range(const std::string& name, const WorldFrames& frames, NameTags tags, bool mirrored) {
    const int n = static_cast<int>(frames.poses.size());
    if (n == 0) return;
    const Skeleton& skeleton = db.skeleton;
    const int joints = skeleton.joint_count();
    const HumanoidMap& map = db.map;
    const int hips = map.joint(HumanoidRole::Hips);
    const int feet[2] = {map.joint(HumanoidRole::LeftFoot), map.joint(HumanoidRole::RightFoot)};
    const int legs[2] = {map.joint(HumanoidRole::LeftUpperLeg), map.joint(HumanoidRole::RightUpperLeg)};
    const int arms[2] = {map.joint(HumanoidRole::LeftUpperArm), map.joint(HumanoidRole::RightUpperArm)};

    std::vector<Vector3d> hips_world(n), left(n);
    std::vector<Transform> hips_model(n);
    std::array<std::vector<Vector3d>, 2> feet_world{std::vector<Vector3d>(n), std::vector<Vector3d>(n)};
    for (int f = 0; f < n; ++f) {
      LocalToModelJob{&skeleton, &frames.poses[f], Transform::Identity(), model}.run();
      hips_model[f] = model[hips];
      hips_world[f] = model[hips].translation();
      Vector3d l = model[legs[0]].translation() - model[legs[1]].translation();
      if (arms[0] >= 0 && arms[1] >= 0) l += model[arms[0]].translation() - model[arms[1]].translation();
      left[f] = Vector3d(l.x(), 0.0, l.z());
      for (int side = 0; side < 2; ++side) feet_world[side][f] = model[feet[side]].translation();
    }
    std::vector<Vector3d> ground = hips_world;
    for (Vector3d& g : ground) g.y() = 0.0;
    ground = smoothed(ground, kPositionSmoothing * options.fps);
    left = smoothed(left, kFacingSmoothing * options.fps);

    MotionRange range;
    range.name = name;
    range.begin = db.frame_count();
    range.end = range.begin + n;
    range.gait = tags.gait.value_or(Gait::Stand);
    if (mirrored && range.gait == Gait::SideLeft)
      range.gait = Gait::SideRight;
    else if (mirrored && range.gait == Gait::SideRight)
      range.gait = Gait::SideLeft;
    if (!tags.gait) {  // no gait word in the name: the clip's median ground speed decides
      std::vector<double> speeds;
      for (int f = 1; f < n; ++f) speeds.push_back((ground[f] - ground[f - 1]).norm() * options.fps);
      std::nth_element(speeds.begin(), speeds.begin() + speeds.size() / 2, speeds.end());
      const double speed = speeds.empty() ? 0.0 : speeds[speeds.size() / 2] / db.leg_length;
      range.gait = speed < 0.3 ? Gait::Stand : speed < 2.2 ? Gait::Walk : Gait::Run;
    }
    range.style = db.find_style(tags.style);
    if (range.style < 0) {
      range.style = static_cast<int>(db.styles.size());
      db.styles.push_back(tags.style);
    }
    range.mirrored = mirrored;
    if (range.style >= 32 - kGaitCount)
      throw std::invalid_argument(
          fmt::format("{}: expected at most {} styles in one database, found more", name, 32 - kGaitCount));
    const std::uint32_t tag = gait_bit(range.gait) | style_tag(range.style);

    std::array<std::vector<char>, 2> contacts;
    for (int side = 0; side < 2; ++side)
      contacts[side] = foot_contacts(feet_world[side], Vector3d::UnitY(), db.leg_length, options.fps);

    for (int f = 0; f < n; ++f) {
      const Vector3d forward =
          Vector3d::UnitY().cross(left[f]).norm() > 1e-9 ? left[f].cross(Vector3d::UnitY()) : Vector3d::UnitZ();
      const Quaterniond facing = facing_rotation(forward);
      const Transform ground_frame = Transform(Eigen::Translation3d(ground[f]) * facing);
      const Transform to_ground = ground_frame.inverse();
      const Pose& pose = frames.poses[f];
      // The hips carry the whole body relative to the ground frame, their ancestors stay at rest: so frames of
      // clips that split the heading between a root and the hips in other ways blend joint by joint.
      const Transform hips_local = above_hips.inverse() * to_ground * hips_model[f];
      for (int j = 0; j < joints; ++j) {
        Quaterniond rotation = pose.rotations[j];
        Vector3d translation = pose.translations[j];
        if (is_above_hips[j]) {
          rotation = skeleton.joint(j).rest_rotation;
          translation = skeleton.joint(j).offset;
        } else if (j == hips) {
          rotation = Quaterniond(hips_local.linear());
          translation = hips_local.translation();
        } else if (skeleton.joint(j).parent < 0) {
          rotation = facing.conjugate() * rotation;
          translation = to_ground * translation;
        }
        db.rotations.push_back(rotation.normalized().cast<float>());
        db.translations.push_back(translation.cast<float>());
      }
      db.root_positions.push_back(ground[f].cast<float>());
      db.root_facings.push_back(facing.cast<float>());
      db.contacts.push_back(static_cast<std::uint8_t>((contacts[0][f] ? 1 : 0) | (contacts[1][f] ? 2 : 0)));
      db.tags.push_back(tag);
    }
    add_features(range, hips_world, feet_world);
    db.ranges.push_back(std::move(range));
  }

  void add_features(const MotionRange& range, const std::vector<Vector3d>& hips,
                    const std::array<std::vector<Vector3d>, 2>& feet) {
    const int n = range.end - range.begin;
    const double fps = options.fps;
    const auto velocity = [&](const std::vector<Vector3d>& p, int f) {
      const int a = std::max(f - 1, 0), b = std::min(f + 1, n - 1);
      return b > a ? Vector3d((p[b] - p[a]) * fps / (b - a)) : Vector3d::Zero();
    };
    const auto ground_at = [&](int f) { return db.root_positions[range.begin + f].cast<double>(); };
    const auto facing_at = [&](int f) { return db.root_facings[range.begin + f].cast<double>(); };
    for (int f = 0; f < n; ++f) {
      const Quaterniond inverse_facing = facing_at(f).conjugate();
      const Vector3d origin = ground_at(f);
      std::array<double, kFeatureCount> x{};
      int i = 0;
      const auto put = [&](const Vector3d& v, int count) {
        for (int c = 0; c < count; ++c) x[i++] = v[c == 1 && count == 2 ? 2 : c];
      };
      for (int side = 0; side < 2; ++side) put(inverse_facing * (feet[side][f] - origin), 3);
      for (int side = 0; side < 2; ++side) put(inverse_facing * velocity(feet[side], f), 3);
      put(inverse_facing * velocity(hips, f), 3);
      std::array<Vector3d, 3> future_position, future_direction;
      for (std::size_t k = 0; k < kTrajectorySeconds.size(); ++k) {
        const int ahead = static_cast<int>(std::lround(kTrajectorySeconds[k] * fps));
        const int g = std::min(f + ahead, n - 1);
        // Past the clip's end the trajectory goes on at the last frame's velocity, facing the same way.
        const Vector3d last_velocity = n > 1 ? Vector3d((ground_at(n - 1) - ground_at(n - 2)) * fps) : Vector3d::Zero();
        const Vector3d position = ground_at(g) + last_velocity * ((f + ahead - g) / fps);
        future_position[k] = inverse_facing * (position - origin);
        future_direction[k] = inverse_facing * (facing_at(g) * Vector3d::UnitZ());
      }
      for (const Vector3d& p : future_position) put(p, 2);
      for (const Vector3d& d : future_direction) put(d, 2);
      for (double v : x) db.raw_features.push_back(static_cast<float>(v));
    }
  }
};

}  // namespace

MotionDatabase build_motion_database(std::span<const DatabaseClip> clips, const DatabaseBuildOptions& options,
                                     const BuildProgress& progress) {
  if (clips.empty()) throw std::invalid_argument("expected at least one clip for the database, found none");
  if (!(std::isfinite(options.fps) && options.fps > 0.0 && options.fps <= 1000.0))
    throw std::invalid_argument(fmt::format("expected a database rate in (0, 1000] fps, found {}", options.fps));
  MotionDatabase db;
  db.fps = options.fps;
  db.skeleton = *clips.front().skeleton;
  db.styles = {"normal"};
  Builder builder{options, db, find_humanoid_reference(db.skeleton, clips.front().clip, std::nullopt),
                  {},      {}, {},
                  {},      {}, Transform::Identity()};
  db.map = builder.reference.detection.map;
  const std::vector<HumanoidRole> missing = db.map.missing_core_roles();
  if (!missing.empty() || !db.map.has(HumanoidRole::LeftFoot) || !db.map.has(HumanoidRole::RightFoot)) {
    std::vector<HumanoidRole> roles = missing;
    for (HumanoidRole foot : {HumanoidRole::LeftFoot, HumanoidRole::RightFoot})
      if (!db.map.has(foot)) roles.push_back(foot);
    throw std::invalid_argument(fmt::format("{}: expected a humanoid skeleton with feet, found no {}",
                                            clips.front().name, Builder::role_list(roles)));
  }
  builder.roots = db.skeleton.roots();
  builder.is_above_hips.assign(db.skeleton.joint_count(), 0);
  std::vector<int> ancestors;
  for (int a = db.skeleton.joint(db.map.joint(HumanoidRole::Hips)).parent; a >= 0; a = db.skeleton.joint(a).parent)
    ancestors.insert(ancestors.begin(), a);
  for (int a : ancestors) {
    builder.is_above_hips[a] = 1;
    builder.above_hips =
        builder.above_hips * Eigen::Translation3d(db.skeleton.joint(a).offset) * db.skeleton.joint(a).rest_rotation;
  }
  builder.model.resize(static_cast<std::size_t>(db.skeleton.joint_count()));

  // Up: from between the upper legs to the head in the reference pose, snapped to the nearest axis.
  LocalToModelJob{&db.skeleton, &builder.reference.pose, Transform::Identity(), builder.model}.run();
  const auto at = [&](HumanoidRole role) { return builder.model[db.map.joint(role)].translation(); };
  const Vector3d body_up =
      at(HumanoidRole::Head) - (at(HumanoidRole::LeftUpperLeg) + at(HumanoidRole::RightUpperLeg)) / 2.0;
  Eigen::Index axis = 0;
  body_up.cwiseAbs().maxCoeff(&axis);
  const Vector3d up = Vector3d::Unit(axis) * (body_up[axis] < 0.0 ? -1.0 : 1.0);
  builder.up_turn = Quaterniond::FromTwoVectors(up, Vector3d::UnitY());
  db.leg_length = (at(HumanoidRole::LeftLowerLeg) - at(HumanoidRole::LeftUpperLeg)).norm() +
                  (at(HumanoidRole::LeftFoot) - at(HumanoidRole::LeftLowerLeg)).norm();
  if (!(db.leg_length > 0.0))
    throw std::invalid_argument(fmt::format("{}: expected legs of some length, found none", clips.front().name));

  std::map<const Skeleton*, RetargetRig> rigs;
  std::map<const Skeleton*, std::pair<HumanoidMap, Pose>> maps;
  std::vector<WorldFrames> sampled;
  std::size_t total_frames = 0;
  for (const DatabaseClip& clip : clips) {
    sampled.push_back(builder.sample(clip, rigs, maps));
    total_frames += sampled.back().poses.size() * (options.mirror ? 2 : 1);
    if (total_frames > static_cast<std::size_t>(kMaxDatabaseFrames))
      throw std::invalid_argument(
          fmt::format("expected at most {} frames in a database, found more (at {})", kMaxDatabaseFrames, clip.name));
  }
  if (total_frames == 0) throw std::invalid_argument("expected clips with frames for the database, found none");
  // The hips' height over the feet in the first frame gives the unit.
  {
    LocalToModelJob{&db.skeleton, &sampled.front().poses.front(), Transform::Identity(), builder.model}.run();
    const double feet_height = std::min(at(HumanoidRole::LeftFoot).y(), at(HumanoidRole::RightFoot).y());
    db.cm_per_unit = estimate_cm_per_unit(at(HumanoidRole::Hips).y() - feet_height + 0.1 * db.leg_length);
  }
  if (options.mirror) {
    std::vector<std::span<const Pose>> all;
    for (const WorldFrames& frames : sampled) all.emplace_back(frames.poses);
    builder.mirror = build_mirror_rig(db.skeleton, db.map, all);
  }

  db.rotations.reserve(total_frames * db.skeleton.joint_count());
  db.translations.reserve(total_frames * db.skeleton.joint_count());
  db.raw_features.reserve(total_frames * kFeatureCount);
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const NameTags tags = tags_from_name(clips[c].name);
    builder.add_range(clips[c].name, sampled[c], tags, false);
    if (options.mirror) {
      WorldFrames mirrored;
      mirrored.poses.resize(sampled[c].poses.size());
      for (std::size_t f = 0; f < mirrored.poses.size(); ++f)
        mirror_pose(*builder.mirror, sampled[c].poses[f], mirrored.poses[f]);
      builder.add_range(clips[c].name + " (mirrored)", mirrored, tags, true);
    }
    if (progress) progress(static_cast<int>(c) + 1, static_cast<int>(clips.size()));
  }

  // Means per feature; one deviation per group (the mean of its features' deviations), so that a group's
  // axes keep their proportions.
  const int n = db.frame_count();
  std::array<double, kFeatureCount> mean{}, variance{};
  for (int f = 0; f < n; ++f)
    for (int k = 0; k < kFeatureCount; ++k) mean[k] += db.raw_features[f * kFeatureCount + k];
  for (double& m : mean) m /= n;
  for (int f = 0; f < n; ++f)
    for (int k = 0; k < kFeatureCount; ++k) {
      const double d = db.raw_features[f * kFeatureCount + k] - mean[k];
      variance[k] += d * d;
    }
  for (int g = 0; g < kFeatureGroupCount; ++g) {
    const auto group = static_cast<FeatureGroup>(g);
    double deviation = 0.0;
    for (int k = feature_group_begin(group); k < feature_group_begin(group) + feature_group_size(group); ++k)
      deviation += std::sqrt(variance[k] / n);
    deviation /= feature_group_size(group);
    for (int k = feature_group_begin(group); k < feature_group_begin(group) + feature_group_size(group); ++k) {
      db.feature_mean[k] = static_cast<float>(mean[k]);
      db.feature_deviation[k] = static_cast<float>(deviation > 1e-9 ? deviation : 1.0);
    }
  }
  return db;
}

void normalize_features(const MotionDatabase& db, const FeatureWeights& weights, std::span<float> features) {
  for (int g = 0; g < kFeatureGroupCount; ++g) {
    const auto group = static_cast<FeatureGroup>(g);
    for (int k = feature_group_begin(group); k < feature_group_begin(group) + feature_group_size(group); ++k)
      features[k] = static_cast<float>((features[k] - db.feature_mean[k]) / db.feature_deviation[k] * weights[group]);
  }
}

std::vector<float> normalized_features(const MotionDatabase& db, const FeatureWeights& weights) {
  std::vector<float> out = db.raw_features;
  for (int f = 0; f < db.frame_count(); ++f)
    normalize_features(db, weights,
                       std::span<float>(out).subspan(static_cast<std::size_t>(f) * kFeatureCount, kFeatureCount));
  return out;
}

void database_pose(const MotionDatabase& db, int frame, Pose& out) {
  const int joints = db.joint_count();
  out.rotations.resize(joints);
  out.translations.resize(joints);
  out.scales.clear();
  const std::size_t base = static_cast<std::size_t>(frame) * joints;
  for (int j = 0; j < joints; ++j) {
    out.rotations[j] = db.rotations[base + j].cast<double>();
    out.translations[j] = db.translations[base + j].cast<double>();
  }
}

Pose database_reference_pose(const MotionDatabase& db) {
  Pose pose = rest_pose(db.skeleton);
  if (detect_humanoid_map(db.skeleton, pose).map.missing_core_roles().empty() || db.frame_count() == 0) return pose;
  // Upright: the first frame of a standing clip where there is one (a run's first frame leans).
  const auto standing =
      std::find_if(db.ranges.begin(), db.ranges.end(), [](const MotionRange& r) { return r.gait == Gait::Stand; });
  database_pose(db, standing == db.ranges.end() ? 0 : standing->begin, pose);
  return pose;
}

std::vector<std::array<GaitMotion, kGaitCount>> MotionDatabase::gait_motions() const {
  // Each frame's speed into its style's and gait's list and its gait's; its step in the facing's frame into
  // their sums (a direction weighted by speed).
  struct Frames {
    std::vector<double> speeds;
    Eigen::Vector2d step = Eigen::Vector2d::Zero();  // x (left), z (ahead)
  };
  std::vector<std::array<Frames, kGaitCount>> own(styles.size());
  std::array<Frames, kGaitCount> every;
  for (const MotionRange& r : ranges)
    for (int f = r.begin + 1; f < r.end; ++f) {
      const Eigen::Vector3d step = (root_positions[f] - root_positions[f - 1]).cast<double>();
      const Eigen::Vector3d local = root_facings[f - 1].cast<double>().conjugate() * step;
      for (Frames* frames :
           {&own[static_cast<std::size_t>(r.style)][static_cast<int>(r.gait)], &every[static_cast<int>(r.gait)]}) {
        frames->speeds.push_back(step.norm() * fps);
        frames->step += Eigen::Vector2d(local.x(), local.z());
      }
    }
  const auto motion = [](Frames& frames) {
    GaitMotion m;
    std::vector<double>& v = frames.speeds;
    if (v.empty()) return m;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    m.speed = v[v.size() / 2];
    m.direction = std::atan2(frames.step.x(), frames.step.y());
    return m;
  };
  std::array<GaitMotion, kGaitCount> fallback{};
  for (int g = 0; g < kGaitCount; ++g) fallback[g] = motion(every[g]);
  std::vector<std::array<GaitMotion, kGaitCount>> out(styles.size());
  for (std::size_t s = 0; s < styles.size(); ++s)
    for (int g = 0; g < kGaitCount; ++g) out[s][g] = own[s][g].speeds.empty() ? fallback[g] : motion(own[s][g]);
  return out;
}

}  // namespace marionette
