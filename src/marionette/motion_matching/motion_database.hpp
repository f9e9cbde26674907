#pragma once
// A motion-matching database: every frame of a set of clips on one skeleton, resampled to one rate, with the
// character's ground frame (the "simulation root"), foot contacts, tags and the feature vectors searched.
//
// Frames are stored in the character's space: the hips' transform is relative to that frame's ground frame
// (the hips projected onto the ground, facing where the body faces) and the hips' ancestors (a BVH's
// "joint_Root") are at rest, so that a frame plays anywhere, facing any way, and frames of different clips
// blend joint by joint. Up is +Y in the database (clips with another up axis are turned at build time).
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "marionette/animation/clip.hpp"
#include "marionette/retarget/humanoid_map.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

// How a clip moves, from its file name (walk, run, dash, walk-back, walk-left/right; anything else stands) or,
// for names that say none of these, from its measured speed.
enum class Gait : std::uint8_t { Stand, Walk, Run, Dash, Back, SideLeft, SideRight };
inline constexpr int kGaitCount = 7;
std::string_view gait_name(Gait gait);  // "stand", "walk", "run", "dash", "back", "side-left", "side-right"
std::uint32_t gait_bit(Gait gait);
inline constexpr std::uint32_t kAllGaits = (1u << kGaitCount) - 1;

// The feature vector of a frame, in this order (27 numbers), each group scaled by 1 / (its standard deviation
// over the database) times its weight:
//   left foot position, right foot position (3 + 3), left foot velocity, right foot velocity (3 + 3), hips
//   velocity (3), all in the ground frame; the ground frame's future position (x, z) at 1/3, 2/3 and 1 s and
//   its future facing (x, z) at the same times, relative to the frame's own ground frame (6 + 6).
enum class FeatureGroup : int { FootPosition, FootVelocity, HipsVelocity, TrajectoryPosition, TrajectoryDirection };
inline constexpr int kFeatureGroupCount = 5;
inline constexpr int kFeatureCount = 27;
inline constexpr std::array<double, 3> kTrajectorySeconds = {1.0 / 3.0, 2.0 / 3.0, 1.0};
std::string_view feature_group_name(FeatureGroup group);  // "foot_position", ..., "trajectory_direction"
// The first feature of a group and its count.
int feature_group_begin(FeatureGroup group);
int feature_group_size(FeatureGroup group);

// Holden's defaults.
struct FeatureWeights {
  std::array<double, kFeatureGroupCount> weights = {0.75, 1.0, 1.0, 1.0, 1.5};
  double& operator[](FeatureGroup g) { return weights[static_cast<int>(g)]; }
  double operator[](FeatureGroup g) const { return weights[static_cast<int>(g)]; }
};
inline constexpr double kMaxFeatureWeight = 100.0;
// Weights as "group=value,..." (feature_group_name's names, values in [0, kMaxFeatureWeight]); groups not
// named keep their value in `base`. Throws std::invalid_argument saying what is wrong:
// `expected GROUP=VALUE with GROUP one of foot_position, ..., found "x"`.
FeatureWeights parse_feature_weights(std::string_view text, FeatureWeights base = {});
// Every group in the form parse_feature_weights reads, in order.
std::string format_feature_weights(const FeatureWeights& weights);

// One clip (or its mirror image) in the database: frames [begin, end).
struct MotionRange {
  std::string name;
  int begin = 0, end = 0;
  Gait gait = Gait::Stand;
  int style = 0;  // index into MotionDatabase::styles
  bool mirrored = false;
};

struct GaitMotion {
  double speed = 0.0;  // median, units per second
  // The mean direction of motion relative to the facing (radians about +Y from +Z, + to the left): about 0
  // for walks, pi for back steps; Bandai's side steps walk towards the side with the body turned that way.
  double direction = 0.0;
};

struct MotionDatabase {
  Skeleton skeleton;
  HumanoidMap map;
  double fps = 60.0;
  double cm_per_unit = 1.0;         // the skeleton's unit in centimetres, estimated from the hips' height
  double leg_length = 0.0;          // upper leg to ankle, in the skeleton's units
  std::vector<std::string> styles;  // "normal" first
  std::vector<MotionRange> ranges;

  // Per frame f and joint j, at f * joint_count + j: the local rotation and translation (roots in the ground
  // frame, which places them in the world).
  std::vector<Eigen::Quaternionf> rotations;
  std::vector<Eigen::Vector3f> translations;
  // Per frame: the ground frame in the world (position on the ground, facing: a rotation about +Y).
  std::vector<Eigen::Vector3f> root_positions;
  std::vector<Eigen::Quaternionf> root_facings;
  std::vector<std::uint8_t> contacts;  // bit 0: left foot on the ground, bit 1: right foot
  std::vector<std::uint32_t> tags;     // gait_bit(gait) | style_tag(style)
  // Raw features (before normalisation), kFeatureCount per frame, and per feature the mean and the standard
  // deviation of its group over the database.
  std::vector<float> raw_features;
  std::array<float, kFeatureCount> feature_mean{}, feature_deviation{};

  int frame_count() const { return static_cast<int>(root_positions.size()); }
  int joint_count() const { return skeleton.joint_count(); }
  // The range a frame belongs to.
  const MotionRange& range_of(int frame) const;
  // Per style and gait, how the ground frame moves over the frames of that gait in that style (over every
  // style's where the style has none); zero where the database has no frames of the gait. One pass.
  std::vector<std::array<GaitMotion, kGaitCount>> gait_motions() const;
  int find_style(std::string_view name) const;  // -1 when absent
};

std::uint32_t style_tag(int style);

// The feature vectors the search reads: (raw - mean) / deviation * weight, kFeatureCount per frame.
std::vector<float> normalized_features(const MotionDatabase& db, const FeatureWeights& weights);
// One feature vector normalised the same way (a query).
void normalize_features(const MotionDatabase& db, const FeatureWeights& weights, std::span<float> features);

// A clip to put into a database, on its own skeleton (which must outlive the build).
struct DatabaseClip {
  std::string name;  // the file's stem: tags come from it
  const Skeleton* skeleton = nullptr;
  const Clip* clip = nullptr;
};

struct DatabaseBuildOptions {
  double fps = 60.0;
  bool mirror = false;  // add each clip's mirror image (left and right swapped by the humanoid map)
};
// Called after each clip with (clips done, clips in all): long builds show progress.
using BuildProgress = std::function<void(int, int)>;

// Every clip resampled at `fps` onto the first clip's skeleton (the database's); a clip on another skeleton
// is retargeted through both skeletons' humanoid maps. Throws std::invalid_argument when a skeleton is not
// humanoid enough (the message lists the missing roles), when no clip has frames, or when the database would
// exceed kMaxDatabaseFrames.
inline constexpr int kMaxDatabaseFrames = 4'000'000;
MotionDatabase build_motion_database(std::span<const DatabaseClip> clips, const DatabaseBuildOptions& options,
                                     const BuildProgress& progress = {});

// Database frame `frame` as a pose in the character's space (roots relative to the ground frame).
void database_pose(const MotionDatabase& db, int frame, Pose& out);
// The pose to retarget the database's skeleton from (retarget_job.hpp), as find_humanoid_reference chooses
// one: the rest pose where it shows a whole humanoid, else the first frame of the first standing clip (or of
// the database): Bandai's rest pose lays every bone along x.
Pose database_reference_pose(const MotionDatabase& db);

// Gait and style from a clip's name: "dataset-1_walk-back_old_002" is Back in style "old"; a name without a
// gait word gives Stand and speed decides at build time.
struct NameTags {
  std::optional<Gait> gait;
  std::string style = "normal";
};
NameTags tags_from_name(std::string_view name);

}  // namespace marionette
