#include "marionette/retarget/humanoid_map.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

#include <fmt/format.h>

#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

constexpr std::array<std::string_view, kHumanoidRoleCount> kRoleNames = {"hips",
                                                                         "spine",
                                                                         "neck",
                                                                         "head",
                                                                         "left_shoulder",
                                                                         "left_upper_arm",
                                                                         "left_forearm",
                                                                         "left_hand",
                                                                         "right_shoulder",
                                                                         "right_upper_arm",
                                                                         "right_forearm",
                                                                         "right_hand",
                                                                         "left_upper_leg",
                                                                         "left_lower_leg",
                                                                         "left_foot",
                                                                         "left_toes",
                                                                         "right_upper_leg",
                                                                         "right_lower_leg",
                                                                         "right_foot",
                                                                         "right_toes"};

// A child's branch is long when it reaches this fraction of the joint's longest branch: at the chest the arms,
// neck and head (CesiumMan's: a fifth of an arm) are; twist and tip joints, at the joint itself, are not.
// Relative to the joint rather than the body, since a root may lie far from the body (Bandai's at the origin).
constexpr double kLongBranch = 0.1;
constexpr std::size_t kMostHipsCandidates = 16;
// A leg must point down (against hips-to-chest) at least this much: cos 60 degrees.
constexpr double kLegDownCosine = 0.5;

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The name without a namespace prefix ("mixamorig:Hips", "Armature|Hips").
std::string_view base_name(std::string_view name) {
  const std::size_t cut = name.find_last_of(":|");
  return cut == std::string_view::npos ? name : name.substr(cut + 1);
}

// The geometry detection works on: positions, tips, children, branch reaches.
struct Body {
  const Skeleton& skeleton;
  std::vector<Eigen::Vector3d> position;
  std::vector<std::optional<Eigen::Vector3d>> tip;  // the farthest end site of a joint, if any
  std::vector<std::vector<int>> children;
  std::vector<double> reach;  // the longest path from the joint down to a tip or leaf
  std::vector<int> depth;
  std::vector<int> shallowest_branch;  // see shallowest_branch_point
  double size = 0.0;

  Body(const Skeleton& s, std::span<const Transform> model)
      : skeleton(s),
        position(static_cast<std::size_t>(s.joint_count())),
        tip(position.size()),
        children(position.size()),
        reach(position.size(), 0.0),
        depth(position.size(), 0) {
    Eigen::AlignedBox3d box;
    for (int j = 0; j < s.joint_count(); ++j) {
      position[j] = model[j].translation();
      box.extend(position[j]);
      const int parent = s.joint(j).parent;
      if (parent >= 0) {
        children[parent].push_back(j);
        depth[j] = depth[parent] + 1;
      }
    }
    for (const EndSite& site : s.end_sites()) {
      const Eigen::Vector3d p = model[site.parent] * site.offset;
      box.extend(p);
      auto& t = tip[site.parent];
      if (!t || (p - position[site.parent]).norm() > (*t - position[site.parent]).norm()) t = p;
    }
    size = box.isEmpty() ? 0.0 : box.sizes().maxCoeff();
    for (int j = s.joint_count() - 1; j >= 0; --j) {  // children after parents: bottom up
      if (tip[j]) reach[j] = (*tip[j] - position[j]).norm();
      for (int c : children[j]) reach[j] = std::max(reach[j], branch_reach(j, c));
    }
    // Bottom up too, so that finding the hips stays linear in the joints however the tree is shaped.
    shallowest_branch.assign(position.size(), -1);
    for (int j = s.joint_count() - 1; j >= 0; --j) {
      if (is_branch_point(j)) {
        shallowest_branch[j] = j;
        continue;
      }
      for (int c : children[j]) {
        const int below = shallowest_branch[c];
        if (below >= 0 && (shallowest_branch[j] < 0 || depth[below] < depth[shallowest_branch[j]]))
          shallowest_branch[j] = below;
      }
    }
  }

  double branch_reach(int joint, int child) const { return (position[child] - position[joint]).norm() + reach[child]; }
  std::vector<int> long_children(int joint) const {
    std::vector<int> out;
    for (int c : children[joint])
      if (branch_reach(joint, c) >= kLongBranch * reach[joint] && branch_reach(joint, c) > 0.0) out.push_back(c);
    return out;
  }
  bool is_branch_point(int joint) const { return long_children(joint).size() >= 3; }

  // From `first` down the longest branch to a leaf.
  std::vector<int> limb(int first) const {
    std::vector<int> chain{first};
    for (int j = first; !children[j].empty();) {
      j = *std::ranges::max_element(children[j], {}, [&](int c) { return branch_reach(chain.back(), c); });
      chain.push_back(j);
    }
    return chain;
  }
  // Where a limb ends: the last joint's tip, or the last joint.
  Eigen::Vector3d limb_end(const std::vector<int>& chain) const {
    return tip[chain.back()].value_or(position[chain.back()]);
  }
  // The shallowest branch point under `joint` (itself included), or -1.
  int shallowest_branch_point(int joint) const { return shallowest_branch[joint]; }
};

// A limb's joints and its end.
std::vector<Eigen::Vector3d> limb_points(const Body& body, const std::vector<int>& limb) {
  std::vector<Eigen::Vector3d> points;
  for (int j : limb) points.push_back(body.position[j]);
  points.push_back(body.limb_end(limb));
  return points;
}

// Assigns a limb's roles from its bones (see detect_humanoid_map). `roles`: the upper, lower, end and extra
// role (shoulder for an arm, toes for a leg: before the upper role, or after the end one).
struct LimbRoles {
  HumanoidRole upper, lower, end, extra;
  bool extra_before;
};

void assign_limb(const Body& body, const std::vector<int>& chain, const LimbRoles& roles, HumanoidMap& map) {
  const auto set = [&](HumanoidRole role, std::size_t index) {
    if (index < chain.size()) map.roles[static_cast<int>(role)] = {chain[index]};
  };
  if (chain.size() == 1) return set(roles.end, 0);
  std::vector<double> bones;
  for (std::size_t i = 0; i + 1 < chain.size(); ++i)
    bones.push_back((body.position[chain[i + 1]] - body.position[chain[i]]).norm());
  if (body.tip[chain.back()]) bones.push_back((*body.tip[chain.back()] - body.position[chain.back()]).norm());
  // A joint named as a shoulder comes before the upper arm, however long its bone (CMU's clavicles are).
  std::size_t upper = 0;
  if (roles.extra_before)
    for (std::size_t i = 0; i + 2 < bones.size(); ++i) {
      const std::string name = lower(base_name(body.skeleton.joint(chain[i]).name));
      if (name.find("shoulder") != std::string::npos || name.find("clavicle") != std::string::npos ||
          name.find("collar") != std::string::npos)
        upper = i + 1;
    }
  for (std::size_t i = upper + 1; i + 1 < bones.size(); ++i)
    if (bones[i] + bones[i + 1] > bones[upper] + bones[upper + 1]) upper = i;
  set(roles.upper, upper);
  set(roles.lower, upper + 1);
  set(roles.end, upper + 2);
  if (roles.extra_before) {
    if (upper > 0) set(roles.extra, upper - 1);
  } else {
    set(roles.extra, upper + 3);
  }
}

constexpr LimbRoles kArm{HumanoidRole::LeftUpperArm, HumanoidRole::LeftForearm, HumanoidRole::LeftHand,
                         HumanoidRole::LeftShoulder, true};
constexpr LimbRoles kLeg{HumanoidRole::LeftUpperLeg, HumanoidRole::LeftLowerLeg, HumanoidRole::LeftFoot,
                         HumanoidRole::LeftToes, false};

LimbRoles on_side(LimbRoles roles, BodySide side) {
  return {sided(roles.upper, side), sided(roles.lower, side), sided(roles.end, side), sided(roles.extra, side),
          roles.extra_before};
}

// The side the names of a limb's joints agree on, if any.
std::optional<BodySide> limb_name_side(const Skeleton& s, const std::vector<int>& chain) {
  std::optional<BodySide> side;
  for (int j : chain) {
    const std::optional<BodySide> named = name_side(s.joint(j).name);
    if (!named) continue;
    if (side && *side != *named) return std::nullopt;
    side = named;
  }
  return side;
}

std::vector<int> path_between(const Skeleton& s, int ancestor, int joint) {  // (ancestor, joint], top down
  std::vector<int> path;
  for (int j = joint; j >= 0 && j != ancestor; j = s.joint(j).parent) path.push_back(j);
  std::ranges::reverse(path);
  return path;
}

}  // namespace

std::string_view humanoid_role_name(HumanoidRole role) { return kRoleNames[static_cast<int>(role)]; }

std::optional<HumanoidRole> parse_humanoid_role(std::string_view name) {
  const auto found = std::ranges::find(kRoleNames, name);
  if (found == kRoleNames.end()) return std::nullopt;
  return static_cast<HumanoidRole>(found - kRoleNames.begin());
}

bool is_chain_role(HumanoidRole role) { return role == HumanoidRole::Spine || role == HumanoidRole::Neck; }

bool is_core_role(HumanoidRole role) {
  switch (role) {
    case HumanoidRole::Hips:
    case HumanoidRole::Spine:
    case HumanoidRole::Head:
    case HumanoidRole::LeftUpperLeg:
    case HumanoidRole::LeftLowerLeg:
    case HumanoidRole::RightUpperLeg:
    case HumanoidRole::RightLowerLeg: return true;
    default: return false;
  }
}

HumanoidRole sided(HumanoidRole left_role, BodySide side) {
  // Each side's four arm (leg) roles follow the left side's four.
  return side == BodySide::Left ? left_role : static_cast<HumanoidRole>(static_cast<int>(left_role) + 4);
}

int HumanoidMap::joint(HumanoidRole role) const {
  const std::span<const int> joints = chain(role);
  return joints.empty() ? -1 : joints.back();
}

std::vector<HumanoidRole> HumanoidMap::missing_core_roles() const {
  std::vector<HumanoidRole> missing;
  for (int r = 0; r < kHumanoidRoleCount; ++r)
    if (is_core_role(static_cast<HumanoidRole>(r)) && roles[r].empty()) missing.push_back(static_cast<HumanoidRole>(r));
  return missing;
}

std::string validate_humanoid_map(const Skeleton& skeleton, const HumanoidMap& map) {
  std::vector<int> role_of(static_cast<std::size_t>(skeleton.joint_count()), -1);
  for (int r = 0; r < kHumanoidRoleCount; ++r) {
    const HumanoidRole role = static_cast<HumanoidRole>(r);
    if (!is_chain_role(role) && map.roles[r].size() > 1)
      return fmt::format("{}: expected one joint, found {}", humanoid_role_name(role), map.roles[r].size());
    for (int j : map.roles[r]) {
      if (j < 0 || j >= skeleton.joint_count())
        return fmt::format("{}: expected a joint index below {}, found {}", humanoid_role_name(role),
                           skeleton.joint_count(), j);
      if (role_of[j] >= 0)
        return fmt::format("{}: expected a joint in no other role, found \"{}\", already {}", humanoid_role_name(role),
                           skeleton.joint(j).name, humanoid_role_name(static_cast<HumanoidRole>(role_of[j])));
      role_of[j] = r;
    }
  }
  return {};
}

HumanoidReference find_humanoid_reference(const Skeleton& skeleton, const Clip* clip, std::optional<double> time) {
  HumanoidReference out;
  out.pose = rest_pose(skeleton);
  if (clip && time) {
    out.time = time;
    ClipPlayer(skeleton, *clip).sample(*time, WrapMode::Clamp, out.pose);
    out.detection = detect_humanoid_map(skeleton, out.pose);
    return out;
  }
  out.detection = detect_humanoid_map(skeleton, out.pose);
  if (!clip || out.detection.map.missing_core_roles().empty()) return out;
  HumanoidReference first = find_humanoid_reference(skeleton, clip, 0.0);
  if (!first.detection.map.missing_core_roles().empty()) return out;
  first.detection.notes.insert(first.detection.notes.begin(),
                               "the rest pose is no humanoid map's pose: the clip's first frame is the reference");
  return first;
}

std::optional<BodySide> name_side(std::string_view joint_name) {
  const std::string_view base = base_name(joint_name);
  const std::string name = lower(base);
  const bool has_left = name.find("left") != std::string::npos, has_right = name.find("right") != std::string::npos;
  if (has_left != has_right) return has_left ? BodySide::Left : BodySide::Right;
  if (has_left) return std::nullopt;
  const auto separated = [](char c) { return c == '_' || c == '.' || c == ' ' || c == '-'; };
  if (name.size() >= 2) {
    const char first = name.front(), last = name.back();
    // "thigh_l", "Arm.L"; "l_thigh"; "LThumb", "RHipJoint" (a capital after the side letter).
    const bool suffix = separated(name[name.size() - 2]) && (last == 'l' || last == 'r');
    const bool prefix =
        (first == 'l' || first == 'r') && (separated(name[1]) || (std::isupper(static_cast<unsigned char>(base[0])) &&
                                                                  std::isupper(static_cast<unsigned char>(base[1]))));
    if (suffix) return last == 'l' ? BodySide::Left : BodySide::Right;
    if (prefix) return first == 'l' ? BodySide::Left : BodySide::Right;
  }
  return std::nullopt;
}

HumanoidDetection detect_humanoid_map(const Skeleton& skeleton, const Pose& reference) {
  HumanoidDetection out;
  std::vector<Transform> model(static_cast<std::size_t>(skeleton.joint_count()));
  if (skeleton.joint_count() == 0 || !LocalToModelJob{&skeleton, &reference, Transform::Identity(), model}.run()) {
    out.notes.push_back("no joints, or a pose that does not fit them");
    return out;
  }
  const Body body(skeleton, model);
  HumanoidMap& map = out.map;
  const auto set = [&](HumanoidRole role, std::vector<int> joints) {
    map.roles[static_cast<int>(role)] = std::move(joints);
  };

  // Hips candidates: branch points with a branch that holds a second one (the chest), shallowest first.
  struct Candidate {
    int hips, chest, spine_child;
  };
  std::vector<Candidate> candidates;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (!body.is_branch_point(j)) continue;
    for (int c : body.long_children(j)) {
      const int point = body.shallowest_branch_point(c);
      if (point >= 0 && (body.position[point] - body.position[j]).norm() > 0.0) {
        candidates.push_back({j, point, c});
        break;
      }
    }
  }
  std::ranges::stable_sort(candidates, {}, [&](const Candidate& c) { return body.depth[c.hips]; });
  if (candidates.empty()) {
    out.notes.push_back("no joint where legs and a spine that carries arms and a neck branch off (the hips)");
    return out;
  }
  // Legs: the hips' other branches that point down (against hips to chest) most; none unless two do.
  const auto find_legs = [&](const Candidate& at) {
    const Eigen::Vector3d up = (body.position[at.chest] - body.position[at.hips]).normalized();
    std::vector<std::vector<int>> legs;
    for (int c : body.long_children(at.hips))
      if (c != at.spine_child) legs.push_back(body.limb(c));
    const auto downness = [&](const std::vector<int>& limb) {
      const Eigen::Vector3d along = body.limb_end(limb) - body.position[limb.front()];
      return along.norm() > 0.0 ? -along.normalized().dot(up) : -1.0;
    };
    std::ranges::sort(legs, std::ranges::greater{}, downness);
    if (legs.size() > 2) legs.resize(2);
    if (legs.size() < 2 || downness(legs[1]) < kLegDownCosine) legs.clear();
    return legs;
  };
  Candidate chosen = candidates.front();
  std::vector<std::vector<int>> legs;
  // The hips are among the shallowest few (Robot's root and Greenman's armature come first); trying every
  // branch point of a hostile tree would take time quadratic in its joints.
  if (candidates.size() > kMostHipsCandidates) candidates.resize(kMostHipsCandidates);
  for (const Candidate& c : candidates)
    if (legs = find_legs(c); !legs.empty()) {
      chosen = c;
      break;
    }
  if (legs.empty()) out.notes.push_back("the hips have no two branches that point down, away from the chest (legs)");
  const int hips = chosen.hips, chest = chosen.chest;
  set(HumanoidRole::Hips, {hips});
  set(HumanoidRole::Spine, path_between(skeleton, hips, chest));
  const Eigen::Vector3d up = (body.position[chest] - body.position[hips]).normalized();

  // The chest's branches: the neck stays nearest the up axis (arms may be raised), the arms are the two
  // farthest from it.
  std::vector<std::vector<int>> branches;
  for (int c : body.long_children(chest)) branches.push_back(body.limb(c));
  const auto lateral = [&](const std::vector<int>& limb) {
    double farthest = 0.0;
    for (const Eigen::Vector3d& p : limb_points(body, limb)) {
      const Eigen::Vector3d d = p - body.position[chest];
      farthest = std::max(farthest, (d - d.dot(up) * up).norm());
    }
    return farthest;
  };
  std::ranges::sort(branches, {}, lateral);
  std::vector<int> neck_chain = branches.front();
  branches.erase(branches.begin());
  std::ranges::reverse(branches);
  if (branches.size() > 2) branches.resize(2);

  const auto head_at =
      std::ranges::find_if(neck_chain, [&](int j) { return lower(base_name(skeleton.joint(j).name)) == "head"; });
  const std::size_t head =
      head_at != neck_chain.end() ? static_cast<std::size_t>(head_at - neck_chain.begin()) : neck_chain.size() - 1;
  set(HumanoidRole::Head, {neck_chain[head]});
  set(HumanoidRole::Neck, std::vector<int>(neck_chain.begin(), neck_chain.begin() + static_cast<std::ptrdiff_t>(head)));

  // Sides: left = up x forward, forward from the feet to the toes.
  std::vector<HumanoidMap> leg_roles(legs.size());
  Eigen::Vector3d forward = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < legs.size(); ++i) {
    assign_limb(body, legs[i], kLeg, leg_roles[i]);
    const int foot = leg_roles[i].joint(HumanoidRole::LeftFoot), toes = leg_roles[i].joint(HumanoidRole::LeftToes);
    if (foot >= 0 && toes >= 0)
      forward += body.position[toes] - body.position[foot];
    else if (foot >= 0 && body.tip[foot])
      forward += *body.tip[foot] - body.position[foot];
  }
  forward -= forward.dot(up) * up;
  const bool geometric_sides = forward.norm() > 1e-3 * body.size;
  const Eigen::Vector3d left = up.cross(forward).normalized();

  // Orders a pair of limbs left then right, by the rest pose where it can tell, else by their names.
  const auto order_pair = [&](std::vector<std::vector<int>>& pair, int from, const char* what) {
    if (pair.size() != 2) return false;
    // The mean of a limb's joints: a CMU hip joint starts at the hips' centre, its leg beside it.
    const auto leftness = [&](const std::vector<int>& limb) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int j : limb) mean += body.position[j];
      return (mean / static_cast<double>(limb.size()) - body.position[from]).dot(left);
    };
    if (geometric_sides) {
      if (leftness(pair[0]) < leftness(pair[1])) std::swap(pair[0], pair[1]);
      const std::optional<BodySide> named0 = limb_name_side(skeleton, pair[0]);
      if (named0 == BodySide::Right || limb_name_side(skeleton, pair[1]) == BodySide::Left) {
        const bool first = named0 == BodySide::Right;
        out.notes.push_back(
            fmt::format("the {} named \"{}\" is on the body's {} side in the rest pose: the pose decides", what,
                        skeleton.joint(pair[first ? 0 : 1].front()).name, first ? "left" : "right"));
      }
      return true;
    }
    const std::optional<BodySide> named0 = limb_name_side(skeleton, pair[0]),
                                  named1 = limb_name_side(skeleton, pair[1]);
    if (named0 && named1 && *named0 != *named1) {
      if (*named0 == BodySide::Right) std::swap(pair[0], pair[1]);
      return true;
    }
    out.notes.push_back(
        fmt::format("the sides of the {}s: no toes to tell forward from and no Left/Right in the names", what));
    return false;
  };
  if (order_pair(legs, hips, "leg"))
    for (int s = 0; s < 2; ++s) assign_limb(body, legs[s], on_side(kLeg, static_cast<BodySide>(s)), map);
  if (order_pair(branches, chest, "arm"))
    for (int s = 0; s < 2; ++s) assign_limb(body, branches[s], on_side(kArm, static_cast<BodySide>(s)), map);
  return out;
}

}  // namespace marionette
