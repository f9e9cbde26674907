#pragma once
// A Joint in one expression, and a skeleton built together with its BVH channels, for tests that build
// skeletons by hand.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "marionette/skeleton/channel_layout.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette::testing {

inline Joint joint(std::string name, int parent, const Eigen::Vector3d& offset) {
  Joint j;
  j.name = std::move(name);
  j.parent = parent;
  j.offset = offset;
  return j;
}

// A joint's channels in a layout, as a vector to compare.
inline std::vector<Channel> channels_of(const ChannelLayout& layout, int joint) {
  return std::vector<Channel>(layout.channels(joint).begin(), layout.channels(joint).end());
}

// A skeleton and its channel layout, joint by joint, as a BVH file declares them.
struct BvhSkeleton {
  Skeleton skeleton;
  ChannelLayout layout;

  int add(std::string name, int parent, const Eigen::Vector3d& offset, std::vector<Channel> channels = {}) {
    layout.add_joint(std::move(channels));
    return skeleton.add_joint(joint(std::move(name), parent, offset));
  }
};

}  // namespace marionette::testing
