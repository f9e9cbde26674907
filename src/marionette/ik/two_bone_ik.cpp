#include "marionette/ik/two_bone_ik.hpp"

#include <algorithm>
#include <cmath>

namespace marionette {
namespace {

// The rotation of a model transform's linear part R S (S diagonal, or R times a uniform scale): its columns
// normalised.
Eigen::Quaterniond rotation_part(const Eigen::Matrix3d& linear) {
  Eigen::Matrix3d r = linear;
  r.colwise().normalize();
  return Eigen::Quaterniond(r).normalized();
}

// The joint's transform relative to its parent, [R S | t].
Transform local_transform(const Pose& pose, int joint) {
  Transform local = Transform::Identity();
  local.linear() = pose.rotations[joint].toRotationMatrix();
  if (!pose.scales.empty()) local.linear() *= pose.scales[joint].asDiagonal();
  local.translation() = pose.translations[joint];
  return local;
}

// One joint's model transform from its parent's, with the arithmetic of LocalToModelJob (so that the two
// agree to the last bit).
void joint_to_model(const Transform& above, const Pose& pose, int joint, Transform& out) {
  Eigen::Matrix3d rotation = pose.rotations[joint].toRotationMatrix();
  if (!pose.scales.empty()) rotation *= pose.scales[joint].asDiagonal();
  const Eigen::Matrix<double, 3, 4>& a = above.matrix();
  Eigen::Matrix<double, 3, 4>& world = out.matrix();
  const Eigen::Vector3d& t = pose.translations[joint];
  for (int c = 0; c < 3; ++c)
    world.col(c) = a.col(0) * rotation(0, c) + a.col(1) * rotation(1, c) + a.col(2) * rotation(2, c);
  world.col(3) = a.col(0) * t.x() + a.col(1) * t.y() + a.col(2) * t.z() + a.col(3);
}

bool in_subtree(std::span<const int> parents, int root, int joint) {
  // Parents come before children, so the walk up ends once it passes below root's index.
  int j = parents[joint];
  while (j > root) j = parents[j];
  return j == root;
}

}  // namespace

bool TwoBoneIkJob::validate() const {
  if (skeleton == nullptr || pose == nullptr) return false;
  const int n = skeleton->joint_count();
  const auto size = static_cast<std::size_t>(n);
  if (root < 0 || mid < 0 || tip < 0 || root >= n || mid >= n || tip >= n) return false;
  if (skeleton->parents()[mid] != root || skeleton->parents()[tip] != mid) return false;
  if (model.size() != size || pose->rotations.size() != size || pose->translations.size() != size ||
      !(pose->scales.empty() || pose->scales.size() == size))
    return false;
  if (!target.allFinite() || (pole && !pole->allFinite()) || !(max_extension > 0 && max_extension <= 1)) return false;
  const Eigen::Vector3d a = model[root].translation(), b = model[mid].translation(), c = model[tip].translation();
  return (b - a).norm() > 0 && (c - b).norm() > 0;
}

bool TwoBoneIkJob::run() const {
  if (!validate()) return false;
  const Eigen::Vector3d a = model[root].translation(), b = model[mid].translation(), c = model[tip].translation();
  const double upper = (b - a).norm(), lower = (c - b).norm();
  const double epsilon = 1e-12 * (upper + lower);
  const Eigen::Vector3d u1 = (b - a) / upper, u2 = (c - b) / lower;

  // The hinge and the knee's current bend angle (0: straight), from the upper bone's direction to the lower's.
  Eigen::Vector3d hinge = u1.cross(u2);
  double bend = std::atan2(hinge.norm(), u1.dot(u2));
  if (hinge.norm() > 1e-9) {
    hinge.normalize();
  } else {
    const Eigen::Matrix3d& knee = model[mid].linear();
    Eigen::Vector3d axis = knee.col(0).normalized();
    if (std::abs(axis.dot(u1)) > 0.9) axis = knee.col(1).normalized();
    hinge = (axis - axis.dot(u1) * u1).normalized();
    bend = u1.dot(u2) > 0 ? 0.0 : kPi;
  }

  // Law of cosines: the bend that puts the tip at the clamped distance d from the root.
  const double shortest = std::abs(upper - lower);
  const double longest = std::max(shortest, max_extension * (upper + lower));
  const Eigen::Vector3d to_target = target - a;
  const double d = std::clamp(to_target.norm(), shortest, longest);
  const double cos_bend = std::clamp((d * d - upper * upper - lower * lower) / (2 * upper * lower), -1.0, 1.0);
  const Eigen::Quaterniond knee_turn(Eigen::AngleAxisd(std::acos(cos_bend) - bend, hinge));

  // The root's turn: the bent tip onto the line to the target, then about that line towards the pole.
  const Eigen::Vector3d bent_tip = b + knee_turn * (c - b) - a;
  Eigen::Quaterniond root_turn = Eigen::Quaterniond::Identity();
  if (bent_tip.norm() > epsilon && to_target.norm() > epsilon)
    root_turn = Eigen::Quaterniond::FromTwoVectors(bent_tip, to_target);
  if (pole && bent_tip.norm() > epsilon) {
    const Eigen::Vector3d line = (root_turn * bent_tip).normalized();
    const Eigen::Vector3d knee = root_turn * (b - a), towards = *pole - a;
    const Eigen::Vector3d knee_off = knee - knee.dot(line) * line, pole_off = towards - towards.dot(line) * line;
    if (knee_off.norm() > epsilon && pole_off.norm() > epsilon) {
      const double twist = std::atan2(line.dot(knee_off.cross(pole_off)), knee_off.dot(pole_off));
      root_turn = Eigen::Quaterniond(Eigen::AngleAxisd(twist, line)) * root_turn;
    }
  }

  // Model-space turns as local rotations: R' = (new parent rotation)^-1 D (old parent rotation) R for a joint
  // whose model rotation turns by D. The root's parent does not move; the mid's turns with the root (which
  // cancels) and the tip's turn undoes both, keeping its model rotation.
  const int parent = skeleton->parents()[root];
  const Transform above = parent >= 0 ? model[parent] : Transform(model[root] * local_transform(*pose, root).inverse());
  const Eigen::Quaterniond above_rotation = rotation_part(above.linear());
  const Eigen::Quaterniond root_rotation = rotation_part(model[root].linear());
  const Eigen::Quaterniond mid_rotation = rotation_part(model[mid].linear());
  pose->rotations[root] =
      (above_rotation.conjugate() * root_turn * above_rotation * pose->rotations[root]).normalized();
  pose->rotations[mid] = (root_rotation.conjugate() * knee_turn * root_rotation * pose->rotations[mid]).normalized();
  pose->rotations[tip] =
      (mid_rotation.conjugate() * (root_turn * knee_turn).conjugate() * mid_rotation * pose->rotations[tip])
          .normalized();

  const std::span<const int> parents = skeleton->parents();
  joint_to_model(above, *pose, root, model[root]);
  for (int j = root + 1; j < skeleton->joint_count(); ++j)
    if (in_subtree(parents, root, j)) joint_to_model(model[parents[j]], *pose, j, model[j]);
  return true;
}

}  // namespace marionette
