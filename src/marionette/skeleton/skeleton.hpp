#pragma once
// A joint hierarchy in parent-before-child order, with the BVH channel layout of each joint.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "marionette/math/euler.hpp"

namespace marionette {

enum class Channel : std::uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

inline bool is_rotation(Channel c) { return c >= Channel::Xrotation; }
inline Axis channel_axis(Channel c) { return static_cast<Axis>(static_cast<int>(c) % 3); }
std::string_view channel_name(Channel c);
std::optional<Channel> parse_channel(std::string_view name);

struct Joint {
  std::string name;
  int parent = -1;                                   // -1 for a root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // rest translation relative to the parent
  std::vector<Channel> channels;                     // in the order a motion row lists them (BVH)
  // The rest of the rest transform: identity for BVH; glTF, FBX and COLLADA nodes have their own.
  Eigen::Quaterniond rest_rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d rest_scale = Eigen::Vector3d::Ones();
};

// A bone tip with no channels of its own (BVH "End Site"): drawn, never animated.
struct EndSite {
  int parent = 0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

class Skeleton {
 public:
  // Appends a joint; its parent must already exist (or be -1) and its name must be new.
  // Returns the joint's index. Throws std::invalid_argument otherwise.
  int add_joint(Joint joint);
  void add_end_site(EndSite site);
  // Removes the last joint (it must have no children or end sites): used when a parsed joint turns out
  // to be a bone tip.
  void pop_joint();

  int joint_count() const { return static_cast<int>(joints_.size()); }
  std::span<const Joint> joints() const { return joints_; }
  const Joint& joint(int index) const { return joints_[index]; }
  std::span<const int> parents() const { return parents_; }
  std::span<const EndSite> end_sites() const { return end_sites_; }
  std::optional<int> find(std::string_view name) const;

  // Motion-row layout: joint i's values start at channel_offset(i).
  int channel_count() const { return channel_count_; }
  int channel_offset(int joint) const { return channel_offsets_[joint]; }
  // The joint's rotation axes in channel order (any count), and its Euler order when it has exactly
  // three rotation channels that form one of the 12 orders.
  std::vector<Axis> rotation_axes(int joint) const;
  std::optional<EulerOrder> euler_order(int joint) const;
  std::vector<int> roots() const;

 private:
  std::vector<Joint> joints_;
  std::vector<EndSite> end_sites_;
  std::vector<int> parents_;
  std::vector<int> channel_offsets_;
  std::unordered_map<std::string, int> index_by_name_;
  int channel_count_ = 0;
};

}  // namespace marionette

namespace marionette {

// Joints and end sites in the order a BVH file lists them: depth first, each joint's end sites after its
// child joints.
struct HierarchyItem {
  bool is_end_site = false;
  int index = 0;  // into joints() or end_sites()
};
std::vector<HierarchyItem> file_order(const Skeleton& skeleton);
// The Euler order in which a joint's rotation is edited (the app's overrides, inverse kinematics): its
// rotation channels' order when they form one (BVH), else XYZ (glTF, FBX, COLLADA).
EulerOrder editing_order(const Skeleton& skeleton, int joint);
// "<parent>_End", the name of an end site in listings (as Blender names bone tips).
std::string end_site_name(const Skeleton& skeleton, int end_site);

}  // namespace marionette
