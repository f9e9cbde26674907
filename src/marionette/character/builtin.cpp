#include "marionette/character/builtin.hpp"

#include "marionette/character/builtin_skin.hpp"
#include "marionette/math/transform.hpp"

#include <cmath>

namespace marionette {
namespace {

using C = Channel;
const std::vector<Channel> kRotation = {C::Zrotation, C::Xrotation, C::Yrotation};

struct JointSpec {
  const char* name;
  const char* parent;
  Eigen::Vector3d offset;
};

// Left is +x. Offsets in centimetres.
const JointSpec kJoints[] = {
    {"Hips", nullptr, {0, 95, 0}},
    {"Spine", "Hips", {0, 10, 0}},
    {"Spine1", "Spine", {0, 12, 0}},
    {"Spine2", "Spine1", {0, 12, 0}},
    {"Neck", "Spine2", {0, 18, 0}},
    {"Head", "Neck", {0, 10, 0}},
    {"LeftShoulder", "Spine2", {3, 12, 0}},
    {"LeftArm", "LeftShoulder", {15, 0, 0}},
    {"LeftForeArm", "LeftArm", {28, 0, 0}},
    {"LeftHand", "LeftForeArm", {25, 0, 0}},
    {"RightShoulder", "Spine2", {-3, 12, 0}},
    {"RightArm", "RightShoulder", {-15, 0, 0}},
    {"RightForeArm", "RightArm", {-28, 0, 0}},
    {"RightHand", "RightForeArm", {-25, 0, 0}},
    {"LeftUpLeg", "Hips", {9, -3, 0}},
    {"LeftLeg", "LeftUpLeg", {0, -44, 0}},
    {"LeftFoot", "LeftLeg", {0, -42, 0}},
    {"LeftToeBase", "LeftFoot", {0, -5, 13}},
    {"RightUpLeg", "Hips", {-9, -3, 0}},
    {"RightLeg", "RightUpLeg", {0, -44, 0}},
    {"RightFoot", "RightLeg", {0, -42, 0}},
    {"RightToeBase", "RightFoot", {0, -5, 13}},
};

const std::pair<const char*, Eigen::Vector3d> kEndSites[] = {
    {"Head", {0, 18, 0}},       {"LeftHand", {18, 0, 0}},    {"RightHand", {-18, 0, 0}},
    {"LeftToeBase", {0, 0, 7}}, {"RightToeBase", {0, 0, 7}},
};

Skeleton humanoid() {
  Skeleton s;
  for (const JointSpec& spec : kJoints) {
    Joint j;
    j.name = spec.name;
    j.parent = spec.parent ? *s.find(spec.parent) : -1;
    j.offset = spec.offset;
    s.add_joint(std::move(j));
  }
  for (const auto& [parent, offset] : kEndSites) s.add_end_site({*s.find(parent), offset});
  return s;
}

// As a BVH file would lay it out: every joint rotates in ZXY, the root also moves.
ChannelLayout humanoid_layout(const Skeleton& s) {
  ChannelLayout layout;
  for (const Joint& joint : s.joints()) {
    std::vector<Channel> channels = kRotation;
    if (joint.parent < 0) channels.insert(channels.begin(), {C::Xposition, C::Yposition, C::Zposition});
    layout.add_joint(std::move(channels));
  }
  return layout;
}

// One leg's angles (degrees) at stride phase p: hip flexion forward, knee and ankle.
struct Leg {
  double hip, knee, ankle;
};
Leg leg_at(double p) {
  const double swing = std::max(0.0, std::cos(p));
  return {25.0 * std::sin(p), 5.0 + 55.0 * swing * swing, 12.0 * swing - 8.0 * std::sin(p)};
}

void set_rotation(const Skeleton& s, const ChannelLayout& layout, std::span<double> row, const char* joint, double z,
                  double x, double y) {
  const int j = *s.find(joint);
  const int first = layout.offset(j) + (s.joint(j).parent < 0 ? 3 : 0);
  row[first] = z;
  row[first + 1] = x;
  row[first + 2] = y;
}

}  // namespace

Character builtin_character() {
  Character c;
  c.source = std::string(kBuiltinSpec);
  c.skeleton = humanoid();
  c.channel_layout = humanoid_layout(c.skeleton);
  const Skeleton& s = c.skeleton;

  constexpr double kStride = 1.1;  // seconds per full gait cycle
  constexpr int kFps = 30;
  constexpr int kCycles = 2;
  ChannelClip walk;
  walk.name = "walk";
  walk.frame_time = 1.0 / kFps;
  walk.layout = *c.channel_layout;
  walk.frame_count = static_cast<int>(std::lround(kCycles * kStride * kFps)) + 1;  // last frame = first
  walk.values.assign(static_cast<std::size_t>(walk.frame_count) * walk.channel_count(), 0.0);
  for (int f = 0; f < walk.frame_count; ++f) {
    const double p = 2.0 * kPi * kCycles * f / (walk.frame_count - 1);
    const auto row = walk.frame(f);
    row[0] = 1.5 * std::sin(p);             // sway over the stance foot
    row[1] = 95.0 + 1.8 * std::cos(2 * p);  // bob: highest at mid-stance
    row[2] = 0.0;
    set_rotation(s, walk.layout, row, "Hips", 2.0 * std::sin(p), 3.0, -6.0 * std::sin(p));
    set_rotation(s, walk.layout, row, "Spine", 0, 1.0, 2.0 * std::sin(p));
    set_rotation(s, walk.layout, row, "Spine1", 0, 1.0, 2.5 * std::sin(p));
    set_rotation(s, walk.layout, row, "Spine2", -1.0 * std::sin(p), 1.0, 3.0 * std::sin(p));
    set_rotation(s, walk.layout, row, "Neck", 0, -2.0, -2.0 * std::sin(p));
    set_rotation(s, walk.layout, row, "Head", 0.8 * std::sin(p), -3.0, -2.0 * std::sin(p));
    // Arms hang at -+72 degrees about z, swing against the legs about their own y, elbows bent forward.
    const double arm_swing = 18.0 * std::sin(p);
    const double elbow = 18.0 + 10.0 * std::max(0.0, std::sin(p));
    const double elbow_r = 18.0 + 10.0 * std::max(0.0, -std::sin(p));
    set_rotation(s, walk.layout, row, "LeftShoulder", -4.0, 0, 0);
    set_rotation(s, walk.layout, row, "RightShoulder", 4.0, 0, 0);
    set_rotation(s, walk.layout, row, "LeftArm", -72.0, 0, arm_swing);
    set_rotation(s, walk.layout, row, "RightArm", 72.0, 0, arm_swing);
    set_rotation(s, walk.layout, row, "LeftForeArm", 0, 0, -elbow);
    set_rotation(s, walk.layout, row, "RightForeArm", 0, 0, elbow_r);
    set_rotation(s, walk.layout, row, "LeftHand", -5.0, 0, 0);
    set_rotation(s, walk.layout, row, "RightHand", 5.0, 0, 0);
    // Negative x rotation swings a leg forward.
    const Leg left = leg_at(p);
    const Leg right = leg_at(p + kPi);
    set_rotation(s, walk.layout, row, "LeftUpLeg", 0, -left.hip, 0);
    set_rotation(s, walk.layout, row, "LeftLeg", 0, left.knee, 0);
    set_rotation(s, walk.layout, row, "LeftFoot", 0, -left.ankle, 0);
    set_rotation(s, walk.layout, row, "RightUpLeg", 0, -right.hip, 0);
    set_rotation(s, walk.layout, row, "RightLeg", 0, right.knee, 0);
    set_rotation(s, walk.layout, row, "RightFoot", 0, -right.ankle, 0);
  }
  c.clips.push_back({std::move(walk)});
  // The skin depends on nothing but code: build it once per process (about 0.1 s).
  static const SkinnedMesh skin = build_skin(c.skeleton, builtin_flesh(c.skeleton), 1.2);
  c.meshes.push_back(skin);
  return c;
}

}  // namespace marionette
