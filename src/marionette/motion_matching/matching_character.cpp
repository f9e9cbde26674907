#include "marionette/motion_matching/matching_character.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "marionette/ik/two_bone_ik.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kStillStick = 0.01;    // a stick shorter than this stands still
constexpr double kNeighbourhood = 0.2;  // seconds around the playing frame that a search skips

Vector3d rotation_vector(Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();
  return 2.0 * std::atan2(s, q.w()) / s * q.vec();
}

Quaterniond from_rotation_vector(const Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return Quaterniond(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
  return Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

Quaterniond heading(double angle) { return Quaterniond(Eigen::AngleAxisd(angle, Vector3d::UnitY())); }
double heading_of(const Quaterniond& facing) {
  const Vector3d z = facing * Vector3d::UnitZ();
  return std::atan2(z.x(), z.z());
}

Quaterniond db_rotation(const MotionDatabase& db, int frame, int joint) {
  return db.rotations[static_cast<std::size_t>(frame) * db.joint_count() + joint].cast<double>();
}
Vector3d db_translation(const MotionDatabase& db, int frame, int joint) {
  return db.translations[static_cast<std::size_t>(frame) * db.joint_count() + joint].cast<double>();
}

// The frame after `frame` within its range, or `frame` itself at the range's end; and the one before.
int next_in_range(const MotionDatabase& db, int frame) { return std::min(frame + 1, db.range_of(frame).end - 1); }

// The database's root motion at a frame: velocity in the frame's own ground frame, and turn rate.
void root_motion(const MotionDatabase& db, int frame, Vector3d& velocity, double& turn) {
  const int next = next_in_range(db, frame);
  const int a = next > frame ? frame : std::max(frame - 1, db.range_of(frame).begin), b = next > frame ? next : frame;
  if (a == b) {
    velocity.setZero();
    turn = 0.0;
    return;
  }
  const Quaterniond facing = db.root_facings[a].cast<double>();
  velocity = facing.conjugate() * (db.root_positions[b] - db.root_positions[a]).cast<double>() * db.fps;
  turn = wrapped_angle(heading_of(db.root_facings[b].cast<double>()) - heading_of(facing)) * db.fps;
}

void joint_velocities(const MotionDatabase& db, int frame, int joint, Vector3d& angular, Vector3d& linear) {
  const int next = next_in_range(db, frame);
  const int a = next > frame ? frame : std::max(frame - 1, db.range_of(frame).begin), b = next > frame ? next : frame;
  if (a == b) {
    angular.setZero();
    linear.setZero();
    return;
  }
  angular = rotation_vector(db_rotation(db, b, joint) * db_rotation(db, a, joint).conjugate()) * db.fps;
  linear = (db_translation(db, b, joint) - db_translation(db, a, joint)) * db.fps;
}

// Strafing along `local` (the stick in the held facing's frame: +z ahead, +x left): the gait that steps that
// way, and the gaits the search may use for it.
Gait strafe_gait(const Vector3d& local, Gait forward) {
  if (std::abs(local.z()) >= std::abs(local.x())) return local.z() >= 0.0 ? forward : Gait::Back;
  return local.x() > 0.0 ? Gait::SideLeft : Gait::SideRight;
}

std::uint32_t strafe_gaits(Gait stepping) {
  return stepping == Gait::Back || stepping == Gait::SideLeft || stepping == Gait::SideRight
             ? gait_bit(stepping)
             : gait_bit(stepping) | gait_bit(Gait::Walk);
}

// The fraction of a leg's full length the locking IK straightens it to.
constexpr double kLegExtension = 0.999;

}  // namespace

const GaitMotion& MatchingDatabase::motion(Gait gait, int style) const {
  if (style < 0 || style >= static_cast<int>(motions.size())) style = 0;
  const GaitMotion& own = motions[style][static_cast<int>(gait)];
  if (own.speed > 0.0) return own;
  if (gait == Gait::Dash) return motion(Gait::Run, style);
  if (gait == Gait::Run) return motion(Gait::Walk, style);
  return motions[style][static_cast<int>(Gait::Walk)];
}

MatchingDatabase prepare_matching_database(const MotionDatabase& db, const FeatureWeights& weights) {
  MatchingDatabase out;
  out.database = &db;
  out.weights = weights;
  out.features = normalized_features(db, weights);
  out.index = build_search_index(db, out.features);
  out.has_standing =
      std::any_of(db.ranges.begin(), db.ranges.end(), [](const MotionRange& r) { return r.gait == Gait::Stand; });
  out.motions = db.gait_motions();
  return out;
}

MatchingState start_matching(const MatchingDatabase& matching, const Vector3d& position, double facing) {
  const MotionDatabase& db = *matching.database;
  MatchingState s;
  const auto standing =
      std::find_if(db.ranges.begin(), db.ranges.end(), [](const MotionRange& r) { return r.gait == Gait::Stand; });
  s.frame = standing == db.ranges.end() ? 0.0 : standing->begin;
  s.root_position = position;
  s.root_facing = facing;
  s.simulation.position = position;
  s.simulation_facing.angle = facing;
  s.desired_facing = facing;
  const int joints = db.joint_count();
  s.rotation_offsets.assign(joints, Vector3d::Zero());
  s.rotation_offset_velocities.assign(joints, Vector3d::Zero());
  s.translation_offsets.assign(joints, Vector3d::Zero());
  s.translation_offset_velocities.assign(joints, Vector3d::Zero());
  return s;
}

bool MatchingUpdateJob::validate() const {
  if (!database || !database->database || !options || !state || !output) return false;
  const MotionDatabase& db = *database->database;
  const int joints = db.joint_count();
  return db.frame_count() > 0 && std::isfinite(dt) && dt >= 0.0 && dt <= 1.0 && input.stick.allFinite() &&
         (!input.strafe_facing || std::isfinite(*input.strafe_facing)) && state->frame >= 0.0 &&
         state->frame < db.frame_count() && static_cast<int>(state->rotation_offsets.size()) == joints &&
         database->index.frame_count == db.frame_count();
}

bool MatchingUpdateJob::run() const {
  if (!validate()) return false;
  const MotionDatabase& db = *database->database;
  const MatchingOptions& o = *options;
  MatchingState& s = *state;
  const int joints = db.joint_count();
  const int style = input.style >= 0 && input.style < static_cast<int>(db.styles.size()) ? input.style : 0;

  // 1. The controller.
  const double stick_length = std::min(input.stick.norm(), 1.0);
  const bool moving = stick_length > kStillStick;
  const Vector3d direction = moving ? Vector3d(input.stick.x(), 0.0, input.stick.y()).normalized() : Vector3d::Zero();
  const Gait gait = input.dash ? Gait::Dash : input.run ? Gait::Run : Gait::Walk;
  double speed = database->speed(gait, style);
  Gait stepping = gait;
  if (input.strafe) {
    if (input.strafe_facing)
      s.strafe_facing = *input.strafe_facing;
    else if (!s.last_input.strafe)
      s.strafe_facing = s.desired_facing;
    // The gait that steps the stick's way relative to the facing held, at its speed, the body turned as that
    // gait's clips turn it from the way they go.
    stepping = strafe_gait(heading(s.strafe_facing).conjugate() * direction, gait);
    if (moving) {
      const GaitMotion& motion = database->motion(stepping, style);
      speed = motion.speed;
      s.desired_facing = wrapped_angle(std::atan2(direction.x(), direction.z()) - motion.direction);
    }
  } else if (moving) {
    s.desired_facing = std::atan2(direction.x(), direction.z());
  }
  const Vector3d desired_velocity = direction * speed * stick_length;
  const double walk_speed = database->speed(Gait::Walk, style);
  const bool sharp = (desired_velocity - s.desired_velocity).norm() > o.sharp_change * walk_speed ||
                     input.strafe != s.last_input.strafe || input.run != s.last_input.run ||
                     input.dash != s.last_input.dash || style != s.last_input.style;
  s.desired_velocity = desired_velocity;
  s.last_input = input;
  s.last_input.style = style;
  s.simulation = s.simulation.advanced(desired_velocity, o.velocity_halflife, dt);
  s.simulation_facing = s.simulation_facing.advanced(s.desired_facing, o.facing_halflife, dt);
  // 2. Playback moves on; the root follows the database's root motion.
  int frame = static_cast<int>(s.frame);
  {
    Vector3d velocity;
    double turn;
    root_motion(db, frame, velocity, turn);
    // The root moves exactly as the playing frame's does, so that its feet stay where it puts them; only the
    // joints below are inertialized.
    s.root_position += heading(s.root_facing) * velocity * dt;
    s.root_facing = wrapped_angle(s.root_facing + turn * dt);
    // Moving, the root turns towards the facing wanted where the clips do not (no side step turns, no start
    // turns), at most `adjustment_turn_rate` at the walk's speed and slower below it: a body turns as it
    // steps, and the locked feet keep their place.
    if (moving && o.adjustment_halflife > 0.0) {
      const double pace = std::min(1.0, velocity.norm() / database->speed(Gait::Walk, style));
      const double limit = o.adjustment_turn_rate * pace * dt,
                   adjust = std::clamp(
                       wrapped_angle(s.desired_facing - s.root_facing) * (1.0 - std::exp2(-dt / o.adjustment_halflife)),
                       -limit, limit);
      s.root_facing = wrapped_angle(s.root_facing + adjust);
    }
  }
  const MotionRange* range = &db.range_of(frame);
  s.frame += dt * db.fps;
  bool at_end = false;
  if (s.frame >= range->end - 1) {
    s.frame = range->end - 1;
    at_end = true;
  }
  frame = static_cast<int>(s.frame);

  // The simulated root is drawn to the animated one (synchronization): the animation, whose feet are on the
  // ground, leads, and the trajectory asked for starts where the character is.
  {
    const double pull = 1.0 - std::exp2(-dt / o.synchronization_halflife);
    s.simulation.position.x() += (s.root_position.x() - s.simulation.position.x()) * pull;
    s.simulation.position.z() += (s.root_position.z() - s.simulation.position.z()) * pull;
    s.simulation_facing.angle += wrapped_angle(s.root_facing - s.simulation_facing.angle) * pull;
  }
  for (std::size_t k = 0; k < kTrajectorySeconds.size(); ++k) {
    s.predicted_positions[k] =
        s.simulation.advanced(desired_velocity, o.velocity_halflife, kTrajectorySeconds[k]).position;
    const double angle = s.simulation_facing.advanced(s.desired_facing, o.facing_halflife, kTrajectorySeconds[k]).angle;
    s.predicted_directions[k] = Vector3d(std::sin(angle), 0.0, std::cos(angle));
  }

  // 3. The search.
  s.since_search += dt;
  s.last_search_transitioned = false;
  if (s.since_search >= o.search_interval - 1e-9 || sharp || at_end) {
    s.since_search = 0.0;
    MotionQuery& query = s.last_query;
    query = MotionQuery{};
    std::copy_n(&db.raw_features[static_cast<std::size_t>(frame) * kFeatureCount], kFeatureCount,
                query.features.begin());
    // The trajectory as the simulated root sees it: the database's is relative to each frame's own root.
    const Quaterniond inverse_root = heading(s.simulation_facing.angle).conjugate();
    int q = feature_group_begin(FeatureGroup::TrajectoryPosition);
    for (const Vector3d& p : s.predicted_positions) {
      const Vector3d local = inverse_root * (p - s.simulation.position);
      query.features[q++] = static_cast<float>(local.x());
      query.features[q++] = static_cast<float>(local.z());
    }
    for (const Vector3d& d : s.predicted_directions) {
      const Vector3d local = inverse_root * d;
      query.features[q++] = static_cast<float>(local.x());
      query.features[q++] = static_cast<float>(local.z());
    }
    normalize_features(db, database->weights, query.features);
    // Released, the stick stands the character still: the database's standing frames (its locomotion may
    // have no stops). Moving, the gaits that face the way they go; strafing, the one that steps the way the
    // stick points relative to the facing held.
    if (!moving && database->has_standing)
      query.gaits = gait_bit(Gait::Stand);
    else if (input.strafe)
      query.gaits = strafe_gaits(stepping);
    else
      query.gaits = gait_bit(Gait::Stand) | gait_bit(Gait::Walk) | gait_bit(Gait::Run) | gait_bit(Gait::Dash);
    // Moving: the style's frames. Stopping: any style's (standing material may exist in one style only).
    query.styles = moving ? style_tag(style) : ~0u << kGaitCount;
    const int neighbourhood = static_cast<int>(std::lround(kNeighbourhood * db.fps));
    query.exclude_begin = std::max(range->begin, frame - neighbourhood);
    query.exclude_end = std::min(range->end, frame + neighbourhood + 1);
    if (!at_end) {
      // Playing on costs what the playing frame costs: a transition must beat it by the bias.
      float cost = 0.0f;
      for (int k = 0; k < kFeatureCount; ++k) {
        const float d = database->features[static_cast<std::size_t>(frame) * kFeatureCount + k] - query.features[k];
        cost += d * d;
      }
      query.cost_to_beat = cost - static_cast<float>(o.transition_bias);
    }
    // The feet that are down stay down: only frames with the playing frame's contacts.
    query.contact_states = static_cast<std::uint8_t>(1u << (db.contacts[frame] & 3));
    const auto started = std::chrono::steady_clock::now();
    MotionSearchJob{&database->index, query, o.search, &s.last_search}.run();
    // Where playing on is no choice (the clip ended, its gait or style is not asked for, or it stands while the
    // stick moves) and nothing beats it, the search widens until a frame does: any contacts, then (moving) any
    // style; and if still none, the same again with any frame beating it (moving: one that moves, or the
    // character would stand on).
    const bool must_leave = at_end || (gait_bit(range->gait) & query.gaits) == 0 ||
                            (moving && ((style_tag(range->style) & query.styles) == 0 || range->gait == Gait::Stand));
    const MotionQuery asked = query;
    for (int pass = 0; pass < 2 && s.last_search.frame < 0 && must_leave && !(pass == 1 && at_end); ++pass) {
      if (pass == 1) {
        query = asked;
        query.cost_to_beat = INFINITY;
        if (moving) query.gaits &= ~gait_bit(Gait::Stand);
        MotionSearchJob{&database->index, query, o.search, &s.last_search}.run();
        if (s.last_search.frame >= 0) break;
      }
      query.contact_states = 0xF;
      MotionSearchJob{&database->index, query, o.search, &s.last_search}.run();
      if (s.last_search.frame < 0 && moving) {
        query.styles = ~0u << kGaitCount;
        MotionSearchJob{&database->index, query, o.search, &s.last_search}.run();
      }
    }
    s.last_search_microseconds =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count();
    ++s.searches;
    if (s.last_search.frame >= 0) {
      const int to = s.last_search.frame;
      for (int j = 0; j < joints; ++j) {
        const Quaterniond offset = from_rotation_vector(s.rotation_offsets[j]) * db_rotation(db, frame, j) *
                                   db_rotation(db, to, j).conjugate();
        s.rotation_offsets[j] = rotation_vector(offset);
        Vector3d from_angular, from_linear, to_angular, to_linear;
        joint_velocities(db, frame, j, from_angular, from_linear);
        joint_velocities(db, to, j, to_angular, to_linear);
        s.rotation_offset_velocities[j] += from_angular - to_angular;
        s.translation_offsets[j] += db_translation(db, frame, j) - db_translation(db, to, j);
        s.translation_offset_velocities[j] += from_linear - to_linear;
      }
      s.frame = to;
      frame = to;
      range = &db.range_of(frame);
      ++s.transitions;
      s.last_search_transitioned = true;
    }
  }

  // 4. The pose: the database's (between two frames), offsets decayed and added, roots on the animated root.
  {
    const Vector3d apart =
        Vector3d(s.root_position.x() - s.simulation.position.x(), 0.0, s.root_position.z() - s.simulation.position.z());
    const double radius = o.clamp_radius * db.leg_length;
    if (apart.norm() > radius) s.root_position = s.simulation.position + apart * (radius / apart.norm());
    s.root_position.y() = 0.0;
  }
  const int next = next_in_range(db, frame);
  const double alpha = s.frame - frame;
  Pose& out = output->pose;
  out.rotations.resize(joints);
  out.translations.resize(joints);
  out.scales.clear();
  const Transform root_frame = Transform(Eigen::Translation3d(s.root_position) * heading(s.root_facing));
  for (int j = 0; j < joints; ++j) {
    decay_offset(s.rotation_offsets[j], s.rotation_offset_velocities[j], o.inertialization_halflife, dt);
    decay_offset(s.translation_offsets[j], s.translation_offset_velocities[j], o.inertialization_halflife, dt);
    const Quaterniond rotation = db_rotation(db, frame, j).slerp(alpha, db_rotation(db, next, j));
    const Vector3d translation = (1.0 - alpha) * db_translation(db, frame, j) + alpha * db_translation(db, next, j);
    out.rotations[j] = (from_rotation_vector(s.rotation_offsets[j]) * rotation).normalized();
    out.translations[j] = translation + s.translation_offsets[j];
    if (db.skeleton.joint(j).parent < 0) {
      out.rotations[j] = heading(s.root_facing) * out.rotations[j];
      out.translations[j] = root_frame * out.translations[j];
    }
  }
  output->model.resize(joints);
  LocalToModelJob{&db.skeleton, &out, Transform::Identity(), output->model}.run();

  // 5. Foot locking.
  const std::array<int, 2> upper = {db.map.joint(HumanoidRole::LeftUpperLeg),
                                    db.map.joint(HumanoidRole::RightUpperLeg)};
  const std::array<int, 2> lower = {db.map.joint(HumanoidRole::LeftLowerLeg),
                                    db.map.joint(HumanoidRole::RightLowerLeg)};
  const std::array<int, 2> feet = {db.map.joint(HumanoidRole::LeftFoot), db.map.joint(HumanoidRole::RightFoot)};
  std::array<std::array<Quaterniond, 3>, 2> animated;
  for (int side = 0; side < 2; ++side) {
    MatchingState::Foot& foot = s.feet[side];
    output->unlocked_feet[side] = output->model[feet[side]].translation();
    foot.contact = (db.contacts[frame] >> side & 1) != 0;
    if (!o.foot_locking) continue;
    const std::array<int, 3> leg = {upper[side], lower[side], feet[side]};
    bool offset = false;
    for (int k = 0; k < 3; ++k) {
      animated[side][k] = out.rotations[leg[k]];
      decay_offset(foot.release_offsets[k], foot.release_velocities[k], o.foot_release_halflife, dt);
      offset |= foot.release_offsets[k].squaredNorm() > 1e-16;
    }
    if (offset) {
      for (int k = 0; k < 3; ++k)
        out.rotations[leg[k]] = (from_rotation_vector(foot.release_offsets[k]) * animated[side][k]).normalized();
      LocalToModelJob{&db.skeleton, &out, Transform::Identity(), output->model}.run();
    }
    const Vector3d shown = output->model[feet[side]].translation();
    const bool contact_began = foot.contact && !foot.had_contact;
    foot.had_contact = foot.contact;
    if (contact_began) {
      foot.locked = true;
      foot.lock_position = shown;
    }
    if (!foot.locked) continue;
    // A lock the foot has left too far behind is dragged along at that distance: the foot slides only by what
    // the body's motion forces.
    const double reach = o.unlock_distance * db.leg_length, lag = (shown - foot.lock_position).norm();
    if (lag > reach) foot.lock_position = shown + (foot.lock_position - shown) * (reach / lag);
  }
  if (!o.foot_locking) return true;
  // The hips lowered as far as a locked foot needs to be within the straight leg's reach (or it would slide
  // along with them), at most `max_hips_drop`, and raised back smoothly.
  double drop = 0.0;
  for (int side = 0; side < 2; ++side) {
    if (!s.feet[side].locked) continue;
    const Vector3d hip = output->model[upper[side]].translation(), knee = output->model[lower[side]].translation();
    const double length =
        kLegExtension * ((knee - hip).norm() + (output->model[feet[side]].translation() - knee).norm());
    const Vector3d to_lock = s.feet[side].lock_position - hip;
    const double across = std::hypot(to_lock.x(), to_lock.z());
    const double below = across < length ? std::sqrt(length * length - across * across) : 0.0;
    drop = std::max(drop, -below - to_lock.y());
  }
  drop = std::min(drop, o.max_hips_drop * db.leg_length);
  s.hips_drop = drop > s.hips_drop ? std::min(drop, s.hips_drop + o.hips_drop_rate * db.leg_length * dt)
                                   : std::max(drop, s.hips_drop * std::exp2(-dt / o.foot_release_halflife));
  const int hips = db.map.joint(HumanoidRole::Hips);
  if (s.hips_drop > 1e-6 * db.leg_length && hips >= 0) {
    const int parent = db.skeleton.joint(hips).parent;
    const Vector3d down(0.0, -s.hips_drop, 0.0);
    out.translations[hips] += parent < 0 ? down : Vector3d(output->model[parent].linear().inverse() * down);
    LocalToModelJob{&db.skeleton, &out, Transform::Identity(), output->model}.run();
  }
  for (int side = 0; side < 2; ++side) {
    MatchingState::Foot& foot = s.feet[side];
    if (!foot.locked) continue;
    const std::array<int, 3> leg = {upper[side], lower[side], feet[side]};
    if ((foot.lock_position - output->model[feet[side]].translation()).norm() >= 1e-6 * db.leg_length) {
      TwoBoneIkJob ik;
      ik.skeleton = &db.skeleton;
      ik.root = upper[side];
      ik.mid = lower[side];
      ik.tip = feet[side];
      ik.target = foot.lock_position;
      ik.max_extension = kLegExtension;
      ik.pose = &out;
      ik.model = output->model;
      ik.run();  // a leg with joints between its roles is not locked (validate() fails)
    }
    if (!foot.contact) {
      // Released: shown locked this once more, then the leg eases back to the animation.
      foot.locked = false;
      for (int k = 0; k < 3; ++k) {
        foot.release_offsets[k] = rotation_vector(out.rotations[leg[k]] * animated[side][k].conjugate());
        foot.release_velocities[k].setZero();
      }
    }
  }
  return true;
}

}  // namespace marionette
