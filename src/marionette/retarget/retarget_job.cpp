#include "marionette/retarget/retarget_job.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "marionette/retarget/reference_geometry.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

using R = HumanoidRole;

// The world rotation of `joint` in `pose`, up its ancestors.
Eigen::Quaterniond world_rotation(const Skeleton& s, const Pose& pose, int joint) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int j = joint; j >= 0; j = s.joint(j).parent) q = pose.rotations[j] * q;
  return q;
}

void check_side(const RetargetSkeleton& side, const char* which) {
  if (!side.skeleton || !side.map || !side.reference)
    throw std::invalid_argument(fmt::format("retarget: no {}", which));
  if (const std::string problem = validate_humanoid_map(*side.skeleton, *side.map); !problem.empty())
    throw std::invalid_argument(fmt::format("retarget: the {} map: {}", which, problem));
  std::vector<std::string_view> missing;
  for (R role : side.map->missing_core_roles()) missing.push_back(humanoid_role_name(role));
  if (!missing.empty())
    throw std::invalid_argument(fmt::format("retarget: the {} map misses {}", which, fmt::join(missing, ", ")));
}

// A rig's vertical: the model axis nearest its body's up in the reference. A reference that leans (a run's
// first frame, Bandai's reference) still stands on the ground, and a Z-up file stays Z-up.
Eigen::Vector3d nearest_axis(const Eigen::Vector3d& v) {
  Eigen::Index i = 0;
  v.cwiseAbs().maxCoeff(&i);
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  axis[i] = v[i] < 0 ? -1.0 : 1.0;
  return axis;
}

// The turn that takes the source's ground onto the target's: its vertical onto the target's, then about that
// vertical its facing (the body's forward, flattened) onto the target's.
Eigen::Quaterniond ground_rotation(const Eigen::Vector3d& source_forward, const Eigen::Vector3d& source_up,
                                   const Eigen::Vector3d& target_forward, const Eigen::Vector3d& target_up) {
  const Eigen::Quaterniond up = Eigen::Quaterniond::FromTwoVectors(source_up, target_up);
  Eigen::Vector3d from = up * source_forward, to = target_forward;
  from -= from.dot(target_up) * target_up;
  to -= to.dot(target_up) * target_up;
  if (from.norm() < 1e-9 || to.norm() < 1e-9) return up;
  return Eigen::AngleAxisd(std::atan2(from.cross(to).dot(target_up), from.dot(to)), target_up) * up;
}

}  // namespace

RetargetRig build_retarget_rig(const RetargetSkeleton& source_side, const RetargetSkeleton& target_side) {
  check_side(source_side, "source");
  check_side(target_side, "target");
  const ReferenceGeometry source(*source_side.skeleton, *source_side.map, *source_side.reference);
  const ReferenceGeometry target(*target_side.skeleton, *target_side.map, *target_side.reference);
  RetargetRig rig;
  rig.source = source_side.skeleton;
  rig.target = target_side.skeleton;
  rig.target_layout = target_side.layout;
  rig.target_rest = rest_pose(*rig.target);

  const Eigen::Quaterniond target_to_source = body_frame_rotation(target.body_frame(), source.body_frame());
  rig.target_from_source = target_to_source.inverse();
  rig.source_reference_inverse.resize(source.world.size());
  for (std::size_t j = 0; j < source.world.size(); ++j) rig.source_reference_inverse[j] = source.world[j].inverse();

  // A = (shortest arc from the G-turned target bone to the source bone) G, stored as A W_t,ref.
  rig.drivers.resize(static_cast<std::size_t>(rig.target->joint_count()));
  const auto drive = [&](int joint, int first, int second, double blend,
                         const std::optional<Eigen::Vector3d>& target_bone,
                         const std::optional<Eigen::Vector3d>& source_bone) {
    Eigen::Quaterniond align = target_to_source;
    if (target_bone && source_bone)
      align = Eigen::Quaterniond::FromTwoVectors(target_to_source * *target_bone, *source_bone) * target_to_source;
    rig.drivers[joint] = {first, second, blend, (align * target.world[joint]).normalized()};
  };
  for (int r = 0; r < kHumanoidRoleCount; ++r) {
    const R role = static_cast<R>(r);
    const std::span<const int> to = target.map.chain(role), from = source.map.chain(role);
    if (!is_chain_role(role)) {
      if (!to.empty() && !from.empty()) drive(to[0], from[0], from[0], 0.0, target.bone(role, 0), source.bone(role, 0));
      continue;
    }
    // Target chain joint i of n follows the source chain [base, from...] at (i + 1) / n of its length.
    const int base = role == R::Spine ? source.map.joint(R::Hips) : source.map.joint(R::Spine);
    const std::size_t m = from.size(), n = to.size();
    const auto element = [&](std::size_t k) { return k == 0 ? base : from[k - 1]; };
    for (std::size_t i = 0; i < n; ++i) {
      const double x = static_cast<double>((i + 1) * m) / static_cast<double>(n);
      const std::size_t k = static_cast<std::size_t>(std::floor(x));
      const std::size_t k2 = std::min(k + 1, m);
      // The source bone on which the target joint's bone lies: the one starting at or before x.
      const std::optional<Eigen::Vector3d> source_bone =
          m == 0 ? std::nullopt
                 : source.bone(role, std::min(x > 0.0 ? static_cast<std::size_t>(std::ceil(x)) - 1 : 0, m - 1));
      drive(to[i], element(k), element(k2), x - static_cast<double>(k), target.bone(role, i), source_bone);
    }
  }

  rig.source_hips = source.map.joint(R::Hips);
  rig.target_hips = target.map.joint(R::Hips);
  rig.source_hips_reference = source.at(rig.source_hips);
  rig.target_hips_reference = target.at(rig.target_hips);
  rig.source_up = nearest_axis(source.body_frame().col(1));
  rig.target_up = nearest_axis(target.body_frame().col(1));
  rig.ground_target_from_source =
      ground_rotation(source.body_frame().col(2), rig.source_up, target.body_frame().col(2), rig.target_up);
  rig.source_leg_length = source.leg_length();
  rig.target_leg_length = target.leg_length();
  rig.leg_ratio = rig.source_leg_length > 0.0 ? rig.target_leg_length / rig.source_leg_length : 1.0;
  for (BodySide side : {BodySide::Left, BodySide::Right}) {
    const int i = static_cast<int>(side);
    rig.source_feet[i] = source.map.joint(sided(R::LeftFoot, side));
    rig.target_feet[i] = target.map.joint(sided(R::LeftFoot, side));
    const auto arm = [&](const ReferenceGeometry& r) {
      return r.map.has(sided(R::LeftForearm, side))
                 ? std::pair(r.map.joint(sided(R::LeftUpperArm, side)), r.map.joint(sided(R::LeftHand, side)))
                 : std::pair(-1, -1);
    };
    const auto [source_upper, source_hand] = arm(source);
    const auto [target_upper, target_hand] = arm(target);
    if (source_upper < 0 || source_hand < 0 || target_upper < 0 || target_hand < 0) continue;
    rig.source_upper_arms[i] = source_upper;
    rig.source_hands[i] = source_hand;
    rig.target_upper_arms[i] = target_upper;
    rig.target_hands[i] = target_hand;
  }
  const double source_arm = source.arm_length(), target_arm = target.arm_length();
  rig.arm_ratio = source_arm > 0.0 && target_arm > 0.0 ? target_arm / source_arm : 1.0;
  return rig;
}

bool RetargetJob::validate() const {
  return rig && rig->source && rig->target && source && output && workspace &&
         source->joint_count() == rig->source->joint_count() && plants.size() <= 2 &&
         rig->drivers.size() == static_cast<std::size_t>(rig->target->joint_count());
}

bool RetargetJob::run() const {
  if (!validate()) return false;
  const Skeleton& target = *rig->target;
  RetargetWorkspace& w = *workspace;
  w.source_model.resize(static_cast<std::size_t>(rig->source->joint_count()));
  if (!LocalToModelJob{rig->source, source, Transform::Identity(), w.source_model}.run()) return false;
  world_rotations(*rig->source, *source, w.source_world);

  const int n = target.joint_count();
  *output = rig->target_rest;
  w.target_world.resize(static_cast<std::size_t>(n));
  w.target_model.resize(static_cast<std::size_t>(n));
  const auto change = [&](int s) { return w.source_world[s] * rig->source_reference_inverse[s]; };
  for (int j = 0; j < n; ++j) {
    const int parent = target.joint(j).parent;
    const Eigen::Quaterniond parent_world = parent < 0 ? Eigen::Quaterniond::Identity() : w.target_world[parent];
    const RetargetRig::Driver& d = rig->drivers[j];
    if (d.first >= 0) {
      const Eigen::Quaterniond world =
          rig->target_from_source * change(d.first).slerp(d.blend, change(d.second)) * d.aligned;
      output->rotations[j] = (parent_world.inverse() * world).normalized();
    }
    w.target_world[j] = parent_world * output->rotations[j];
    const Transform parent_model = parent < 0 ? Transform::Identity() : w.target_model[parent];
    if (j == rig->target_hips) {
      const Eigen::Vector3d moved = rig->ground_target_from_source *
                                    (w.source_model[rig->source_hips].translation() - rig->source_hips_reference);
      output->translations[j] = parent_model.inverse() * (rig->target_hips_reference + rig->leg_ratio * moved);
    }
    Transform local = Transform::Identity();
    local.translate(output->translations[j]).rotate(output->rotations[j]);
    if (!output->scales.empty()) local.scale(output->scales[j]);
    w.target_model[j] = parent_model * local;
  }

  // The feet first, then the hands, each a solve of its own so that hand goals leave the legs as they are.
  const auto solve = [&] {
    if (w.effectors.empty()) return;
    IkSolveJob ik;
    ik.skeleton = &target;
    ik.layout = rig->target_layout;
    ik.start = output;
    ik.effectors = w.effectors;
    ik.chain_length = 2;  // the lower and upper leg; the forearm and upper arm
    ik.options.max_iterations = 12;
    ik.options.tolerance = 1e-3 * rig->target_leg_length;
    ik.workspace = &w.ik;
    ik.output = output;
    ik.run();
  };
  w.effectors.clear();
  for (std::size_t side = 0; side < plants.size(); ++side)
    if (plants[side].planted && rig->target_feet[side] >= 0)
      w.effectors.push_back({rig->target_feet[side], plants[side].position, 1.0});
  solve();
  if (!hand_goals) return true;
  w.effectors.clear();
  for (int side = 0; side < 2; ++side) {
    const int hand = rig->target_hands[side];
    if (hand < 0) continue;
    // The feet's solve moved only the legs: the upper arm is where it was retargeted.
    const Eigen::Vector3d reach = w.source_model[rig->source_hands[side]].translation() -
                                  w.source_model[rig->source_upper_arms[side]].translation();
    w.effectors.push_back({hand,
                           w.target_model[rig->target_upper_arms[side]].translation() +
                               rig->arm_ratio * (rig->target_from_source * reach),
                           1.0});
  }
  solve();
  // The forearm turned under the hand: give the hand back the world rotation it was retargeted to.
  for (const IkEffector& e : w.effectors) {
    const int parent = target.joint(e.joint).parent;
    const Eigen::Quaterniond parent_world =
        parent < 0 ? Eigen::Quaterniond::Identity() : world_rotation(target, *output, parent);
    output->rotations[e.joint] = (parent_world.inverse() * w.target_world[e.joint]).normalized();
  }
  return true;
}

}  // namespace marionette
