#pragma once
// A joint hierarchy in parent-before-child order: what defines a skeleton, whatever file it came from. How a
// BVH motion row lays out its joints' channels is apart from it (ChannelLayout, channel_layout.hpp).
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

namespace marionette {

struct Joint {
  std::string name;
  int parent = -1;                                   // -1 for a root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // rest translation relative to the parent
  // The rest of the rest transform: identity for BVH; glTF, FBX and COLLADA nodes have their own.
  Eigen::Quaterniond rest_rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d rest_scale = Eigen::Vector3d::Ones();
};

// A bone tip, no joint of its own (BVH "End Site"): drawn, never animated.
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

  int joint_count() const { return static_cast<int>(joints_.size()); }
  std::span<const Joint> joints() const { return joints_; }
  const Joint& joint(int index) const { return joints_[index]; }
  std::span<const int> parents() const { return parents_; }
  std::span<const EndSite> end_sites() const { return end_sites_; }
  std::optional<int> find(std::string_view name) const;
  std::vector<int> roots() const;

 private:
  std::vector<Joint> joints_;
  std::vector<EndSite> end_sites_;
  std::vector<int> parents_;
  std::unordered_map<std::string, int> index_by_name_;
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
// "<parent>_End", the name of an end site in listings (as Blender names bone tips).
std::string end_site_name(const Skeleton& skeleton, int end_site);

}  // namespace marionette
