#include "marionette/retarget/reference_geometry.hpp"

#include <stdexcept>

#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {

using R = HumanoidRole;

ReferenceGeometry::ReferenceGeometry(const Skeleton& skeleton_, const HumanoidMap& map_, const Pose& reference)
    : skeleton(skeleton_), map(map_), model(static_cast<std::size_t>(skeleton.joint_count())) {
  const LocalToModelJob fk{&skeleton, &reference, Transform::Identity(), model};
  if (!fk.run()) throw std::invalid_argument("a reference pose does not fit its skeleton");
  world_rotations(skeleton, reference, world);
}

void world_rotations(const Skeleton& skeleton, const Pose& pose, std::vector<Eigen::Quaterniond>& out) {
  out.resize(static_cast<std::size_t>(skeleton.joint_count()));
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const int parent = skeleton.joint(j).parent;
    const auto i = static_cast<std::size_t>(j);
    out[i] = parent < 0 ? pose.rotations[i] : out[static_cast<std::size_t>(parent)] * pose.rotations[i];
  }
}

std::optional<Eigen::Vector3d> ReferenceGeometry::tip(int joint) const {
  std::optional<Eigen::Vector3d> best;
  const auto consider = [&](const Eigen::Vector3d& p) {
    if ((p - at(joint)).norm() > 0.0 && (!best || (p - at(joint)).norm() > (*best - at(joint)).norm())) best = p;
  };
  for (const EndSite& site : skeleton.end_sites())
    if (site.parent == joint) consider(model[static_cast<std::size_t>(joint)] * site.offset);
  if (best) return best;
  for (int c = joint + 1; c < skeleton.joint_count(); ++c)
    if (skeleton.joint(c).parent == joint) consider(at(c));
  return best;
}

int ReferenceGeometry::next_joint(R role, std::size_t index) const {
  const std::span<const int> chain = map.chain(role);
  if (index + 1 < chain.size()) return chain[index + 1];
  switch (role) {
    case R::Spine: return map.has(R::Neck) ? map.chain(R::Neck).front() : map.joint(R::Head);
    case R::Neck: return map.joint(R::Head);
    default: break;
  }
  // Each limb's four roles (shoulder, upper, lower, hand; upper, lower, foot, toes) follow one another.
  const int r = static_cast<int>(role), first_limb_role = static_cast<int>(R::LeftShoulder);
  const int base = first_limb_role + (r - first_limb_role) / 4 * 4;
  return r - base < 3 ? map.joint(static_cast<R>(r + 1)) : -1;
}

std::optional<Eigen::Vector3d> ReferenceGeometry::bone(R role, std::size_t index) const {
  if (role == R::Hips || role == R::Head) return std::nullopt;
  const int joint = map.chain(role)[index];
  const int next = next_joint(role, index);
  const std::optional<Eigen::Vector3d> end = next >= 0 ? std::optional<Eigen::Vector3d>(at(next)) : tip(joint);
  if (!end || (*end - at(joint)).norm() == 0.0) return std::nullopt;
  return (*end - at(joint)).normalized();
}

Eigen::Matrix3d ReferenceGeometry::body_frame() const {
  const Eigen::Vector3d up = (at(R::Head) - (at(R::LeftUpperLeg) + at(R::RightUpperLeg)) / 2.0).normalized();
  // Across the first pair of left and right joints that are apart (Greenman's upper legs are at one place).
  Eigen::Vector3d left = Eigen::Vector3d::UnitX();
  for (R role : {R::LeftUpperLeg, R::LeftLowerLeg, R::LeftUpperArm, R::LeftHand}) {
    if (!map.has(role) || !map.has(sided(role, BodySide::Right))) continue;
    const Eigen::Vector3d across = at(role) - at(sided(role, BodySide::Right));
    if ((across - across.dot(up) * up).norm() > 1e-9 * across.norm() && across.norm() > 0.0) {
      left = across;
      break;
    }
  }
  left = (left - left.dot(up) * up).normalized();
  Eigen::Matrix3d frame;
  frame << left, up, left.cross(up);
  return frame;
}

double ReferenceGeometry::leg_length() const {
  double total = 0.0;
  for (BodySide side : {BodySide::Left, BodySide::Right}) {
    const int upper = map.joint(sided(R::LeftUpperLeg, side)), lower = map.joint(sided(R::LeftLowerLeg, side));
    const int foot = map.joint(sided(R::LeftFoot, side));
    total += (at(lower) - at(upper)).norm();
    if (foot >= 0)
      total += (at(foot) - at(lower)).norm();
    else if (const auto end = tip(lower))
      total += (*end - at(lower)).norm();
  }
  return total / 2.0;
}

double ReferenceGeometry::arm_length() const {
  double total = 0.0;
  int arms = 0;
  for (BodySide side : {BodySide::Left, BodySide::Right}) {
    const int upper = map.joint(sided(R::LeftUpperArm, side)), fore = map.joint(sided(R::LeftForearm, side));
    const int hand = map.joint(sided(R::LeftHand, side));
    if (upper < 0 || fore < 0 || hand < 0) continue;
    total += (at(fore) - at(upper)).norm() + (at(hand) - at(fore)).norm();
    ++arms;
  }
  return arms > 0 ? total / arms : 0.0;
}

Eigen::Quaterniond body_frame_rotation(const Eigen::Matrix3d& from, const Eigen::Matrix3d& to) {
  return Eigen::Quaterniond(Eigen::Matrix3d(to * from.transpose())).normalized();
}

}  // namespace marionette
