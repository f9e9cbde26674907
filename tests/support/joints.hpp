#pragma once
// A Joint in one expression, for tests that build skeletons by hand.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "marionette/skeleton/skeleton.hpp"

namespace marionette::testing {

inline Joint joint(std::string name, int parent, const Eigen::Vector3d& offset, std::vector<Channel> channels = {}) {
  Joint j;
  j.name = std::move(name);
  j.parent = parent;
  j.offset = offset;
  j.channels = std::move(channels);
  return j;
}

}  // namespace marionette::testing
