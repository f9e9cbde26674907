#include "marionette/motion_matching/mirror.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace marionette {
namespace {

// The 24 signed permutation matrices with determinant -1: the reflections that keep a frame's axes as axes.
std::vector<Eigen::Matrix3d> axis_reflections() {
  std::vector<Eigen::Matrix3d> out;
  std::array<int, 3> order = {0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d n = Eigen::Matrix3d::Zero();
      for (int row = 0; row < 3; ++row) n(row, order[row]) = (signs >> row & 1) ? -1.0 : 1.0;
      if (n.determinant() < 0.0) out.push_back(n);
    }
  } while (std::next_permutation(order.begin(), order.end()));
  return out;
}

}  // namespace

MirrorRig build_mirror_rig(const Skeleton& skeleton, const HumanoidMap& map,
                           std::span<const std::span<const Pose>> clips) {
  const int joints = skeleton.joint_count();
  MirrorRig rig;
  rig.partner.resize(joints);
  rig.parents.assign(skeleton.parents().begin(), skeleton.parents().end());
  for (int j = 0; j < joints; ++j) rig.partner[j] = j;
  std::vector<std::vector<int>> children(joints), end_sites(joints);
  for (int j = 0; j < joints; ++j)
    if (skeleton.joint(j).parent >= 0) children[skeleton.joint(j).parent].push_back(j);
  for (int e = 0; e < static_cast<int>(skeleton.end_sites().size()); ++e)
    end_sites[skeleton.end_sites()[e].parent].push_back(e);

  // Pairs from the roles, then their children pairwise, depth first.
  std::vector<std::pair<int, int>> pending;
  for (int r = 0; r < kHumanoidRoleCount; ++r) {
    const auto role = static_cast<HumanoidRole>(r);
    if (!humanoid_role_name(role).starts_with("left_")) continue;
    const HumanoidRole right = sided(role, BodySide::Right);
    const std::span<const int> a = map.chain(role), b = map.chain(right);
    if (a.size() != b.size()) continue;
    for (std::size_t i = 0; i < a.size(); ++i) pending.emplace_back(a[i], b[i]);
  }
  while (!pending.empty()) {
    const auto [a, b] = pending.back();
    pending.pop_back();
    if (a == b || rig.partner[a] != a || rig.partner[b] != b) continue;
    rig.partner[a] = b;
    rig.partner[b] = a;
    if (children[a].size() == children[b].size())
      for (std::size_t i = 0; i < children[a].size(); ++i) pending.emplace_back(children[a][i], children[b][i]);
  }

  // Each joint's rotations summed over every frame given.
  std::vector<Eigen::Matrix3d> sum(joints, Eigen::Matrix3d::Zero());
  double frames = 0.0;
  for (std::span<const Pose> clip : clips)
    for (const Pose& pose : clip) {
      for (int j = 0; j < joints; ++j) sum[j] += pose.rotations[j].toRotationMatrix();
      frames += 1.0;
    }

  const std::vector<Eigen::Matrix3d> candidates = axis_reflections();
  rig.frames.assign(joints, Eigen::Matrix3d::Identity());
  for (int j = 0; j < joints; ++j) {
    const int m = rig.partner[j];
    const int parent = skeleton.joint(j).parent;
    const Eigen::Matrix3d& parent_frame = parent >= 0 ? rig.frames[parent] : rig.world;
    double best_score = INFINITY;
    for (const Eigen::Matrix3d& n : candidates) {
      double offset_error = 0.0, offset_length = 1e-12;
      const auto compare = [&](const Eigen::Vector3d& own, const Eigen::Vector3d& partners) {
        offset_error += (own - n * partners).norm();
        offset_length += own.norm();
      };
      if (children[j].size() == children[m].size())
        for (std::size_t i = 0; i < children[j].size(); ++i)
          compare(skeleton.joint(children[j][i]).offset, skeleton.joint(rig.partner[children[j][i]]).offset);
      if (end_sites[j].size() == end_sites[m].size())
        for (std::size_t i = 0; i < end_sites[j].size(); ++i)
          compare(skeleton.end_sites()[end_sites[j][i]].offset, skeleton.end_sites()[end_sites[m][i]].offset);
      const double data_error = frames > 0.0 ? (sum[j] - parent_frame * sum[m] * n).norm() / frames : 0.0;
      // Offsets first (they are exact where they say anything), then the motion.
      const double score = 10.0 * offset_error / offset_length + data_error;
      if (score < best_score) best_score = score, rig.frames[j] = n;
    }
  }
  return rig;
}

void mirror_pose(const MirrorRig& rig, const Pose& pose, Pose& out) {
  const int joints = pose.joint_count();
  out.rotations.resize(joints);
  out.translations.resize(joints);
  out.scales.clear();
  for (int j = 0; j < joints; ++j) {
    const int m = rig.partner[j];
    const Eigen::Matrix3d& parent_frame = rig.parents[j] >= 0 ? rig.frames[rig.parents[j]] : rig.world;
    out.rotations[j] = Eigen::Quaterniond(parent_frame * pose.rotations[m].toRotationMatrix() * rig.frames[j]);
    out.translations[j] = parent_frame * pose.translations[m];
  }
}

}  // namespace marionette
