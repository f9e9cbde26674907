#include "marionette/pose_prior/pose_features.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "marionette/retarget/reference_geometry.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// log: the rotation vector of a rotation, angle in [0, pi].
Eigen::Vector3d rotation_log(const Eigen::Quaterniond& q) {
  Eigen::Quaterniond c = q.normalized();
  if (c.w() < 0) c.coeffs() = -c.coeffs();
  const double s = c.vec().norm();
  if (s < 1e-12) return 2.0 * c.vec();
  return (2.0 * std::atan2(s, c.w()) / s) * c.vec();
}

// J_l^-1(phi): d log(exp([d]) R) / dd at d = 0, where phi = log R.
Eigen::Matrix3d inverse_left_jacobian(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d k = skew(phi);
  const double c =
      theta < 1e-5 ? 1.0 / 12.0 : 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() - 0.5 * k + c * k * k;
}

// The hips' model rotation and height from the chain root..hips.
struct HipsFrame {
  Eigen::Quaterniond rotation;
  double height;
};
HipsFrame hips_frame(const PoseFeatureBinding& b, const Pose& pose) {
  Transform model = Transform::Identity();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  for (int j : b.hips_chain) {
    const auto i = static_cast<std::size_t>(j);
    Transform local = Transform::Identity();
    local.linear() = pose.rotations[i].toRotationMatrix();
    if (!pose.scales.empty()) local.linear() *= pose.scales[i].asDiagonal();
    local.translation() = pose.translations[i];
    model = model * local;
    rotation = rotation * pose.rotations[i];
  }
  return {rotation.normalized(), model.translation().y()};
}

// A change of the hips' rotation with its heading (the turn of its forward, +z, about +y) taken out.
Eigen::Quaterniond without_heading(const Eigen::Quaterniond& change) {
  const Eigen::Vector3d forward = change * Eigen::Vector3d::UnitZ();
  const double heading = std::atan2(forward.x(), forward.z());
  return Eigen::AngleAxisd(-heading, Eigen::Vector3d::UnitY()) * change;
}

// Tilt (3) and height (1) of the hips.
Eigen::Vector4d hips_features(const PoseFeatureBinding& b, const Pose& pose) {
  const HipsFrame frame = hips_frame(b, pose);
  const Eigen::Quaterniond change = b.to_layout_axes * (frame.rotation * b.hips_reference_world_inverse) *
                                    b.to_layout_axes.conjugate() * b.hips_mean_offset;
  Eigen::Vector4d out;
  out.head<3>() = rotation_log(without_heading(change));
  out(3) = (frame.height - b.hips_reference_height) / b.leg_length + b.height_offset;
  return out;
}

// Each joint's model-space rotation (parents come first in a skeleton).
std::vector<Eigen::Quaterniond> world_rotations(const Skeleton& skeleton, const Pose& pose) {
  std::vector<Eigen::Quaterniond> world(static_cast<std::size_t>(skeleton.joint_count()));
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const int parent = skeleton.joint(j).parent;
    const auto i = static_cast<std::size_t>(j);
    world[i] =
        (parent < 0 ? pose.rotations[i] : world[static_cast<std::size_t>(parent)] * pose.rotations[i]).normalized();
  }
  return world;
}

bool is_below(const Skeleton& skeleton, int joint, int ancestor) {
  for (int a = skeleton.joint(joint).parent; a >= 0; a = skeleton.joint(a).parent)
    if (a == ancestor) return true;
  return false;
}

// Whether `skeleton` is the layout's rig: every layout joint by name below its hips, and no other joint there.
bool is_layout_rig(const PoseFeatureLayout& layout, const Skeleton& skeleton) {
  const std::optional<int> hips = skeleton.find(layout.hips);
  if (!hips) return false;
  for (const PoseFeatureJoint& joint : layout.joints) {
    const std::optional<int> j = skeleton.find(joint.name);
    if (!j || !is_below(skeleton, *j, *hips)) return false;
  }
  int below = 0;
  for (int j = 0; j < skeleton.joint_count(); ++j) below += is_below(skeleton, j, *hips) ? 1 : 0;
  return below == static_cast<int>(layout.joints.size());
}

// The lowest of the legs' joints (upper leg to toes, both sides), model y.
double lowest_leg_height(const ReferenceGeometry& geometry) {
  double lowest = geometry.at(HumanoidRole::LeftUpperLeg).y();
  for (BodySide side : {BodySide::Left, BodySide::Right})
    for (HumanoidRole role :
         {HumanoidRole::LeftUpperLeg, HumanoidRole::LeftLowerLeg, HumanoidRole::LeftFoot, HumanoidRole::LeftToes})
      if (geometry.map.has(sided(role, side))) lowest = std::min(lowest, geometry.at(sided(role, side)).y());
  return lowest;
}

double distance(const std::vector<Transform>& model, int a, int b) {
  return (model[static_cast<std::size_t>(a)].translation() - model[static_cast<std::size_t>(b)].translation()).norm();
}

constexpr std::string_view kBodyPartNames[kBodyPartCount] = {"legs", "torso", "left_arm", "right_arm"};

}  // namespace

std::string_view body_part_name(BodyPart part) { return kBodyPartNames[static_cast<int>(part)]; }

std::optional<BodyPart> parse_body_part(std::string_view name) {
  for (int p = 0; p < kBodyPartCount; ++p)
    if (kBodyPartNames[p] == name) return static_cast<BodyPart>(p);
  return std::nullopt;
}

BodyPart body_part_of_role(HumanoidRole role) {
  switch (role) {
    case HumanoidRole::Spine:
    case HumanoidRole::Neck:
    case HumanoidRole::Head: return BodyPart::Torso;
    case HumanoidRole::LeftShoulder:
    case HumanoidRole::LeftUpperArm:
    case HumanoidRole::LeftForearm:
    case HumanoidRole::LeftHand: return BodyPart::LeftArm;
    case HumanoidRole::RightShoulder:
    case HumanoidRole::RightUpperArm:
    case HumanoidRole::RightForearm:
    case HumanoidRole::RightHand: return BodyPart::RightArm;
    default: return BodyPart::Legs;
  }
}

bool PoseFeatureBinding::covers(int joint) const {
  for (const std::vector<int>& chain : chains)
    if (std::find(chain.begin(), chain.end(), joint) != chain.end()) return true;
  return std::find(hips_chain.begin(), hips_chain.end(), joint) != hips_chain.end();
}

PoseFeatureLayout make_pose_feature_layout(const Skeleton& skeleton, const Pose& reference, const HumanoidMap& map,
                                           const Pose* mean_pose) {
  const Pose& mean = mean_pose ? *mean_pose : reference;
  const int hips = map.joint(HumanoidRole::Hips);
  if (hips < 0) throw std::invalid_argument("a pose prior needs a skeleton with hips");
  std::vector<Transform> model(static_cast<std::size_t>(skeleton.joint_count()));
  LocalToModelJob{&skeleton, &reference, Transform::Identity(), model}.run();

  PoseFeatureLayout layout;
  layout.hips = skeleton.joint(hips).name;
  const std::vector<Eigen::Quaterniond> world_rotation = world_rotations(skeleton, reference);
  layout.hips_reference_world = world_rotation[static_cast<std::size_t>(hips)];
  layout.hips_reference_height = model[static_cast<std::size_t>(hips)].translation().y();
  // Upper leg to foot, the mean of the sides that have them.
  double legs = 0.0;
  int sides = 0;
  for (BodySide side : {BodySide::Left, BodySide::Right}) {
    const int upper = map.joint(sided(HumanoidRole::LeftUpperLeg, side));
    const int lower = map.joint(sided(HumanoidRole::LeftLowerLeg, side));
    const int foot = map.joint(sided(HumanoidRole::LeftFoot, side));
    if (upper < 0 || lower < 0 || foot < 0) continue;
    legs += distance(model, upper, lower) + distance(model, lower, foot);
    ++sides;
  }
  if (sides == 0 || !(legs > 0.0)) throw std::invalid_argument("a pose prior needs a skeleton with legs");
  layout.leg_length = legs / sides;

  // What another rig aligns to when the prior binds to it; a map without its core roles binds to this rig only.
  std::optional<ReferenceGeometry> geometry;
  if (map.missing_core_roles().empty()) {
    geometry.emplace(skeleton, map, mean);
    layout.alignment = {geometry->body_frame(), geometry->world[static_cast<std::size_t>(hips)], geometry->at(hips).y(),
                        lowest_leg_height(*geometry)};
  }
  const std::vector<Eigen::Quaterniond> mean_world = world_rotations(skeleton, mean);

  // Every joint below the hips, with its role where the map gives one; parents come first, so a joint without
  // a role finds its parent's part already set.
  std::vector<BodyPart> part(static_cast<std::size_t>(skeleton.joint_count()), BodyPart::Legs);
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (!is_below(skeleton, j, hips)) continue;
    PoseFeatureJoint joint;
    joint.name = skeleton.joint(j).name;
    for (int r = 0; r < kHumanoidRoleCount; ++r) {
      const auto chain = map.chain(static_cast<HumanoidRole>(r));
      const auto found = std::find(chain.begin(), chain.end(), j);
      if (found == chain.end()) continue;
      joint.role = static_cast<HumanoidRole>(r);
      joint.role_index = static_cast<int>(found - chain.begin());
    }
    const int parent = skeleton.joint(j).parent;
    joint.part = joint.role       ? body_part_of_role(*joint.role)
                 : parent == hips ? BodyPart::Legs
                                  : part[static_cast<std::size_t>(parent)];
    part[static_cast<std::size_t>(j)] = joint.part;
    joint.reference_local = reference.rotations[static_cast<std::size_t>(j)].normalized();
    joint.reference_parent_world = world_rotation[static_cast<std::size_t>(skeleton.joint(j).parent)];
    joint.mean_local = mean.rotations[static_cast<std::size_t>(j)].normalized();
    joint.mean_parent_world = mean_world[static_cast<std::size_t>(parent)];
    if (geometry && joint.role)
      joint.mean_bone = geometry->bone(*joint.role, static_cast<std::size_t>(joint.role_index));
    layout.joints.push_back(joint);
  }
  return layout;
}

Pose training_mean_pose(const Skeleton& skeleton, int hips, std::span<const Pose> poses, const Pose& first) {
  // Quaternions summed on `near`'s side, then normalised; `near` where they cancel.
  const auto aligned = [](const Eigen::Quaterniond& q, const Eigen::Quaterniond& near) {
    return q.dot(near) < 0.0 ? Eigen::Vector4d(-q.coeffs()) : Eigen::Vector4d(q.coeffs());
  };
  const auto average = [](const Eigen::Vector4d& sum, const Eigen::Quaterniond& near) {
    return sum.norm() > 1e-9 ? Eigen::Quaterniond(sum / sum.norm()) : near;
  };
  const auto n = static_cast<std::size_t>(skeleton.joint_count());
  std::vector<Transform> model(n);
  const auto hips_height = [&](const Pose& pose) {
    LocalToModelJob{&skeleton, &pose, Transform::Identity(), model}.run();
    return model[static_cast<std::size_t>(hips)].translation().y();
  };
  const auto h = static_cast<std::size_t>(hips);
  const auto hips_world = [&](const Pose& pose) {  // rotations only, as world_rotations
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (int j = hips; j >= 0; j = skeleton.joint(j).parent) q = pose.rotations[static_cast<std::size_t>(j)] * q;
    return q.normalized();
  };
  const Eigen::Quaterniond first_hips = hips_world(first);
  std::vector<Eigen::Vector4d> sums(n, Eigen::Vector4d::Zero());
  Eigen::Vector4d tilt_sum = Eigen::Vector4d::Zero();
  double height_sum = 0.0;
  for (const Pose& pose : poses) {
    for (std::size_t j = 0; j < n; ++j) sums[j] += aligned(pose.rotations[j], first.rotations[j]);
    const Eigen::Quaterniond change = hips_world(pose) * first_hips.conjugate();
    tilt_sum += aligned(without_heading(change), Eigen::Quaterniond::Identity());
    height_sum += hips_height(pose);
  }
  Pose mean = first;
  for (std::size_t j = 0; j < n; ++j)
    if (is_below(skeleton, static_cast<int>(j), hips)) mean.rotations[j] = average(sums[j], first.rotations[j]);
  // The hips' world rotation the mean tilt gives, under their parents' rotations in `first`.
  const Eigen::Quaterniond parent_world = first_hips * first.rotations[h].conjugate();
  mean.rotations[h] =
      (parent_world.conjugate() * average(tilt_sum, Eigen::Quaterniond::Identity()) * first_hips).normalized();
  int top = hips;
  while (skeleton.joint(top).parent >= 0) top = skeleton.joint(top).parent;
  mean.translations[static_cast<std::size_t>(top)].y() +=
      height_sum / static_cast<double>(poses.size()) - hips_height(mean);
  return mean;
}

PoseFeatureBinding bind_pose_features(const PoseFeatureLayout& layout, const Skeleton& skeleton, const Pose& reference,
                                      const HumanoidMap* map) {
  PoseFeatureBinding b;
  b.joint_count = skeleton.joint_count();
  const auto add_chain = [&](std::size_t k, std::vector<int> chain, const Eigen::Matrix3d& pre,
                             const Eigen::Matrix3d& post) {
    const bool present = !chain.empty();
    b.chains.push_back(std::move(chain));
    b.pre.push_back(pre);
    b.post.push_back(post);
    if (present)
      for (int d = 0; d < 3; ++d) b.present.push_back(PoseFeatureLayout::joint_feature(k, d));
  };
  const auto finish = [&] {
    for (int j = b.hips; j >= 0; j = skeleton.joint(j).parent) b.hips_chain.insert(b.hips_chain.begin(), j);
    for (int d = 0; d < PoseFeatureLayout::kHipsFeatures; ++d) b.present.push_back(layout.hips_feature(d));
    return b;
  };

  if (is_layout_rig(layout, skeleton)) {
    b.hips = *skeleton.find(layout.hips);
    b.hips_reference_world_inverse = layout.hips_reference_world.inverse();
    b.hips_reference_height = layout.hips_reference_height;
    b.leg_length = layout.leg_length;
    for (std::size_t k = 0; k < layout.joints.size(); ++k) {
      const PoseFeatureJoint& joint = layout.joints[k];
      const Eigen::Matrix3d parent = joint.reference_parent_world.toRotationMatrix();
      add_chain(k, {*skeleton.find(joint.name)}, parent,
                joint.reference_local.toRotationMatrix().transpose() * parent.transpose());
    }
    return finish();
  }

  b.hips = map == nullptr ? -1 : map->joint(HumanoidRole::Hips);
  if (b.hips < 0) throw std::invalid_argument(fmt::format("the skeleton has no hips (\"{}\" or by role)", layout.hips));
  if (!map->missing_core_roles().empty())
    throw std::invalid_argument("a pose prior binds to another rig through a humanoid map with every core role");
  if (!layout.alignment)
    throw std::invalid_argument(
        "the pose prior keeps no mean pose to align another rig to (a file before version 3): learn it again to "
        "use it on another rig");
  const PoseFeatureLayout own = make_pose_feature_layout(skeleton, reference, *map);
  const ReferenceGeometry geometry(skeleton, *map, reference);
  b.hips_reference_world_inverse = own.hips_reference_world.inverse();
  // The hips' height standing as M stands: over this reference's lowest leg joint by as much as the reference
  // holds them, that joint as high over the ground as M's is (scaled by the legs).
  b.hips_reference_height = own.hips_reference_height - lowest_leg_height(geometry) +
                            layout.alignment->lowest_leg_height * own.leg_length / layout.leg_length;
  b.leg_length = own.leg_length;
  b.hips_mean_offset = layout.alignment->hips_world * layout.hips_reference_world.conjugate();
  b.height_offset = (layout.alignment->hips_height - layout.hips_reference_height) / layout.leg_length;

  // The layout joint each skeleton joint stands for, by role. A chain of another length (two spine joints onto
  // three) is matched by the place along it: layout element k of m onto element round((k + 1) n / m) - 1 of
  // n, where retargeting puts the layout's joint k + 1 (retarget_job.hpp); a layout element that falls on an
  // element already taken is left out.
  const auto n = static_cast<std::size_t>(skeleton.joint_count());
  std::array<int, kHumanoidRoleCount> layout_chain_length{};
  for (const PoseFeatureJoint& joint : layout.joints)
    if (joint.role) {
      int& length = layout_chain_length[static_cast<std::size_t>(*joint.role)];
      length = std::max(length, joint.role_index + 1);
    }
  struct Stand {
    int layout_joint = -1;
    std::size_t chain_index = 0;  // its place in its role's chain on this rig
  };
  std::vector<Stand> stands_for(n);
  std::vector<int> found(layout.joints.size(), -1);
  for (std::size_t k = 0; k < layout.joints.size(); ++k) {
    const PoseFeatureJoint& joint = layout.joints[k];
    if (!joint.role) continue;
    const auto chain = map->chain(*joint.role);
    if (chain.empty()) continue;
    const int m = layout_chain_length[static_cast<std::size_t>(*joint.role)];
    const auto count = static_cast<long>(chain.size());
    const long place =
        std::clamp(std::lround(static_cast<double>((joint.role_index + 1) * count) / m) - 1, 0L, count - 1);
    const int j = chain[static_cast<std::size_t>(place)];
    if (j == b.hips || !is_below(skeleton, j, b.hips) || stands_for[static_cast<std::size_t>(j)].layout_joint >= 0)
      continue;
    found[k] = j;
    stands_for[static_cast<std::size_t>(j)] = {static_cast<int>(k), static_cast<std::size_t>(place)};
  }
  // This rig posed like the layout's mean pose M, in its own axes: W_al = G^-1 A W_ref with G the turn onto M's
  // body frame and A = (the shortest arc from the G-turned bone to M's) G, as retargeting aligns a target
  // (retarget_job.hpp). Joints without a layout joint keep their reference rotation under their parent.
  const Eigen::Quaterniond to_layout = body_frame_rotation(geometry.body_frame(), layout.alignment->body_frame);
  b.to_layout_axes = to_layout;
  std::vector<Eigen::Quaterniond> aligned(n);
  for (std::size_t j = 0; j < n; ++j) {
    const int parent = skeleton.joint(static_cast<int>(j)).parent;
    const Stand& stand = stands_for[j];
    if (stand.layout_joint < 0) {
      aligned[j] = parent < 0 || static_cast<int>(j) == b.hips
                       ? geometry.world[j]
                       : (aligned[static_cast<std::size_t>(parent)] * reference.rotations[j]).normalized();
      continue;
    }
    const PoseFeatureJoint& joint = layout.joints[static_cast<std::size_t>(stand.layout_joint)];
    const std::optional<Eigen::Vector3d> bone = geometry.bone(*joint.role, stand.chain_index);
    if (bone && joint.mean_bone) {
      const Eigen::Quaterniond arc = Eigen::Quaterniond::FromTwoVectors(to_layout * *bone, *joint.mean_bone);
      aligned[j] = (to_layout.conjugate() * arc * to_layout * geometry.world[j]).normalized();
    } else if (*joint.role == HumanoidRole::Head) {
      aligned[j] = geometry.world[j];  // the body frames align it
    } else {
      // A hand or toes without a bone on one rig (Bandai's end sites lie on their joints): it keeps its
      // reference pose under its parent, not its world rotation, which would bend a T-pose's wrist down with
      // an arm that hangs in the layout's reference.
      aligned[j] = (aligned[static_cast<std::size_t>(parent)] * reference.rotations[j]).normalized();
    }
  }
  // The layout's rig, carried from M: W_s = G W W_al^-1 G^-1 W_M for every joint that stands for one, so its
  // local rotation is L_s = W_M,p^-1 G W_al,a (L_a+1 ... L_j) W_al,j^-1 G^-1 W_M,j and its feature
  // f = log(W_p,ref L_s L_j,ref^-1 W_p,ref^-1), where a (the anchor) is the joint's nearest ancestor that stands
  // for a layout joint, or the hips. Joints between the two that stand for none turn with the feature: a spine
  // joint more than the layout's rig has.
  for (std::size_t k = 0; k < layout.joints.size(); ++k) {
    const int j = found[k];
    if (j < 0) {
      add_chain(k, {}, Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity());
      continue;
    }
    std::vector<int> chain = {j};
    int anchor = skeleton.joint(j).parent;
    for (; anchor != b.hips && stands_for[static_cast<std::size_t>(anchor)].layout_joint < 0;
         anchor = skeleton.joint(anchor).parent)
      chain.insert(chain.begin(), anchor);
    const PoseFeatureJoint& joint = layout.joints[k];
    const Eigen::Quaterniond mean_world = joint.mean_parent_world * joint.mean_local;
    add_chain(k, std::move(chain),
              (joint.reference_parent_world * joint.mean_parent_world.conjugate() * to_layout *
               aligned[static_cast<std::size_t>(anchor)])
                  .toRotationMatrix(),
              (aligned[static_cast<std::size_t>(j)].conjugate() * to_layout.conjugate() * mean_world *
               joint.reference_local.conjugate() * joint.reference_parent_world.conjugate())
                  .toRotationMatrix());
  }
  return finish();
}

void pose_features(const PoseFeatureBinding& b, const Pose& pose, Eigen::VectorXd& out) {
  out.resize(b.dimensions());
  Eigen::Index row = 0;
  for (std::size_t k = 0; k < b.chains.size(); ++k) {
    const std::vector<int>& chain = b.chains[k];
    if (chain.empty()) continue;
    Eigen::Quaterniond locals = pose.rotations[static_cast<std::size_t>(chain[0])];
    for (std::size_t i = 1; i < chain.size(); ++i) locals = locals * pose.rotations[static_cast<std::size_t>(chain[i])];
    const Eigen::Matrix3d r = b.pre[k] * locals.toRotationMatrix() * b.post[k];
    out.segment<3>(row) = rotation_log(Eigen::Quaterniond(r));
    row += 3;
  }
  out.segment<4>(row) = hips_features(b, pose);
}

void pose_feature_jacobian(const PoseFeatureBinding& b, const Pose& pose, const Eigen::VectorXd& features,
                           std::vector<FeatureJacobianBlock>& out) {
  out.clear();
  int row = 0;
  for (std::size_t k = 0; k < b.chains.size(); ++k) {
    const std::vector<int>& chain = b.chains[k];
    if (chain.empty()) continue;
    // f = log(P L_1 .. exp([w_i]) L_i .. L_r Q) = log(exp([M_i w_i]) P L_1 .. L_r Q) with M_i = P L_1 .. L_i-1:
    // df/dw_i = J_l^-1(f) M_i.
    FeatureJacobianBlock block;
    block.row = row;
    block.rows = 3;
    block.variable_blocks = chain;
    block.values.resize(3, 3 * static_cast<Eigen::Index>(chain.size()));
    Eigen::Matrix3d m = inverse_left_jacobian(features.segment<3>(row)) * b.pre[k];
    for (std::size_t i = 0; i < chain.size(); ++i) {
      block.values.middleCols<3>(3 * static_cast<Eigen::Index>(i)) = m;
      if (i + 1 < chain.size()) m = m * pose.rotations[static_cast<std::size_t>(chain[i])].toRotationMatrix();
    }
    out.push_back(std::move(block));
    row += 3;
  }
  // The hips: central differences over the chain's rotations and the root's translation.
  FeatureJacobianBlock hips;
  hips.row = row;
  hips.rows = PoseFeatureLayout::kHipsFeatures;
  hips.variable_blocks = b.hips_chain;
  hips.variable_blocks.push_back(b.joint_count);
  hips.values.resize(hips.rows, 3 * static_cast<Eigen::Index>(hips.variable_blocks.size()));
  Pose probe = pose;
  constexpr double h = 1e-6;
  for (std::size_t v = 0; v < hips.variable_blocks.size(); ++v) {
    const int block = hips.variable_blocks[v];
    for (int d = 0; d < 3; ++d) {
      Eigen::Vector4d plus, minus;
      for (int sign : {1, -1}) {
        if (block < b.joint_count) {
          const auto i = static_cast<std::size_t>(block);
          probe.rotations[i] =
              Eigen::Quaterniond(Eigen::AngleAxisd(sign * h, Eigen::Vector3d::Unit(d))) * pose.rotations[i];
        } else {
          probe.translations[0](d) = pose.translations[0](d) + sign * h * b.leg_length;
        }
        (sign > 0 ? plus : minus) = hips_features(b, probe);
        if (block < b.joint_count)
          probe.rotations[static_cast<std::size_t>(block)] = pose.rotations[static_cast<std::size_t>(block)];
        else
          probe.translations[0] = pose.translations[0];
      }
      const double step = block < b.joint_count ? h : h * b.leg_length;
      hips.values.col(static_cast<Eigen::Index>(3 * v) + d) = (plus - minus) / (2.0 * step);
    }
  }
  out.push_back(std::move(hips));
}

Eigen::MatrixXd pose_feature_rows(const PoseFeatureBinding& binding, std::span<const Pose> poses) {
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(poses.size()), binding.dimensions());
  Eigen::VectorXd f;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    pose_features(binding, poses[i], f);
    rows.row(static_cast<Eigen::Index>(i)) = f.transpose();
  }
  return rows;
}

}  // namespace marionette
