#pragma once
// A character driven by motion matching, one update per displayed frame:
//  1. the controller: the stick becomes a desired velocity (the database's speed for the gait) and facing;
//     critically damped springs move the simulated root and predict its trajectory at 1/3, 2/3 and 1 s;
//  2. the search, every `search_interval` and when the input changes sharply or the clip ends: the frame whose
//     features (the playing frame's feet and hips, the predicted trajectory) cost least, if it beats playing on;
//  3. inertialization: at a transition each joint's offset from the old pose to the new (rotation and
//     translation, with their velocities) is kept and decays by a spring, so nothing pops;
//  4. the animated root follows the database's root motion; the simulated root is drawn to it (so the feet
//     need not slide to follow the controller), and it is kept within `clamp_radius` of the simulated root;
//     where the clips do not turn it the way wanted, it turns there itself, at a walking body's rate;
//  5. foot locking: a foot stays where its contact began (two-bone IK on the leg, the hips lowered a little
//     where the lock is out of reach), dragged only when the animated foot gets too far from it, and is
//     released smoothly when the contact ends.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "marionette/math/transform.hpp"
#include "marionette/motion_matching/motion_database.hpp"
#include "marionette/motion_matching/motion_search.hpp"
#include "marionette/motion_matching/springs.hpp"
#include "marionette/skeleton/pose.hpp"

namespace marionette {

struct MatchingInput {
  Eigen::Vector2d stick = Eigen::Vector2d::Zero();  // desired direction on the ground (world x, z), length 0..1
  bool run = false, dash = false;
  // Facing held while moving any way: ahead, back steps and side steps. The body turns from the facing held
  // as far as the gait that steps the stick's way needs (Bandai's side steps face the way they go).
  bool strafe = false;
  // While strafing: the facing to hold (radians about +Y from +Z; the camera's heading in the app), or none
  // to hold the one the character wanted when the strafe began.
  std::optional<double> strafe_facing;
  int style = 0;  // a MotionDatabase::styles index
};

struct MatchingOptions {
  FeatureWeights weights;
  SearchMethod search = SearchMethod::Boxes;
  double search_interval = 0.1;  // seconds between searches
  // How much less than playing on (in normalised squared feature units) a frame must cost to be jumped to:
  // transitions that gain little only blend one gait cycle into a similar one.
  double transition_bias = 0.1;
  double velocity_halflife = 0.27;  // the simulated root's velocity spring
  double facing_halflife = 0.27;    // and its facing's
  double inertialization_halflife = 0.1;
  double synchronization_halflife = 0.05;  // the simulated root drawn to the animated one
  double clamp_radius = 0.25;              // leg lengths the animated root may be from the simulated one
  double adjustment_halflife = 0.2;        // the animated root turned towards the facing wanted (0: never)
  double adjustment_turn_rate = 2.0;       // radians a second at most, at the walk's speed
  bool foot_locking = true;
  double unlock_distance = 0.6;  // leg lengths a locked foot may lag its animated position
  double foot_release_halflife = 0.1;
  // The hips lowered (at most this many leg lengths, at most `hips_drop_rate` leg lengths a second) so that
  // a locked foot stays within the leg's reach rather than slide with it.
  double max_hips_drop = 0.05;
  double hips_drop_rate = 0.25;
  // A sharp change of input searches at once: the desired velocity turning by more than this (m/s-like
  // units: a fraction of the walk speed) or a toggle of strafe, gait or style.
  double sharp_change = 0.5;
};

// Everything an update reads and writes between frames.
struct MatchingState {
  // The controller's simulated root, and what it wants.
  VelocitySpring simulation;
  HeadingSpring simulation_facing;
  double desired_facing = 0.0;
  double strafe_facing = 0.0;  // the facing held while strafing (the body turns from it as the gait needs)
  Eigen::Vector3d desired_velocity = Eigen::Vector3d::Zero();
  // The predicted trajectory (world): positions and facings at kTrajectorySeconds.
  std::array<Eigen::Vector3d, 3> predicted_positions{}, predicted_directions{};

  // Playback: the database frame playing (fractional: frames advance by dt * fps), the animated root.
  double frame = 0.0;
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();
  double root_facing = 0.0;

  // Inertialization offsets per joint: rotation (scaled angle axis) and translation, with velocities.
  std::vector<Eigen::Vector3d> rotation_offsets, rotation_offset_velocities;
  std::vector<Eigen::Vector3d> translation_offsets, translation_offset_velocities;
  double hips_drop = 0.0;  // how far the hips are lowered for the locked feet (units)

  // Search bookkeeping.
  double since_search = 1e9;
  MatchingInput last_input;
  int searches = 0, transitions = 0;
  MotionQuery last_query;  // what the last search asked, and its answer
  MotionSearchResult last_search;
  double last_search_microseconds = 0.0;
  bool last_search_transitioned = false;

  // Feet, left then right.
  struct Foot {
    bool locked = false;
    Eigen::Vector3d lock_position = Eigen::Vector3d::Zero();
    // From the release of a lock on: the leg's local rotation offsets (upper leg, lower leg, foot; scaled angle
    // axis) from the animated leg to the leg last shown locked, decaying with their velocities. In joint space,
    // so that a leg released straight bends back smoothly (through IK, positions near full extension would snap
    // the knee).
    std::array<Eigen::Vector3d, 3> release_offsets{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d::Zero()};
    std::array<Eigen::Vector3d, 3> release_velocities{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                      Eigen::Vector3d::Zero()};
    bool contact = false;      // the playing frame's
    bool had_contact = false;  // at the update before: a foot locks only where a contact begins
  };
  std::array<Foot, 2> feet;
};

// The search data and the speeds the controller asks for, built once per database and set of weights.
struct MatchingDatabase {
  const MotionDatabase* database = nullptr;
  std::vector<float> features;  // normalised
  MotionSearchIndex index;
  FeatureWeights weights;
  // Per style and gait: how the database moves (median speed in units/s, direction), the style's own where
  // it has that gait.
  std::vector<std::array<GaitMotion, kGaitCount>> motions;
  bool has_standing = false;  // frames tagged Stand

  // A gait the whole database lacks moves as the one it falls back on: dash as run, run as walk.
  const GaitMotion& motion(Gait gait, int style) const;
  double speed(Gait gait, int style) const { return motion(gait, style).speed; }
};
MatchingDatabase prepare_matching_database(const MotionDatabase& db, const FeatureWeights& weights);

// A character standing at `position` facing `facing` (radians about +Y from +Z), playing the first frame of
// the database's first standing range (or frame 0).
MatchingState start_matching(const MatchingDatabase& db, const Eigen::Vector3d& position, double facing);

struct MatchingOutput {
  Pose pose;                                       // local, roots in the world
  std::vector<Transform> model;                    // world transforms of every joint
  std::array<Eigen::Vector3d, 2> unlocked_feet{};  // where the feet were before locking (world)
};

struct MatchingUpdateJob {
  const MatchingDatabase* database = nullptr;
  const MatchingOptions* options = nullptr;
  MatchingInput input;
  double dt = 1.0 / 60.0;
  MatchingState* state = nullptr;
  MatchingOutput* output = nullptr;

  bool validate() const;
  // Returns false, changing nothing, when validate() fails.
  bool run() const;
};

}  // namespace marionette
