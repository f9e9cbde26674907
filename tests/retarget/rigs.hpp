#pragma once
// The humanoid rigs of ../shared/data the retargeting tests run on, loaded once each.
#include <map>
#include <string>

#include "marionette/character/character.hpp"
#include "support/shared_data.hpp"

namespace marionette::testing {

inline const char* const kBandaiWalk = "bvh/bandai-locomotion/dataset-2_walk_normal_001.bvh";
inline const char* const kBandaiStyledWalk = "bvh/bandai-styles/dataset-1_walk_active_001.bvh";

// "builtin:" or a path under the shared data folder.
inline const Character& rig(const std::string& spec) {
  static std::map<std::string, Character> loaded;
  const auto found = loaded.find(spec);
  if (found != loaded.end()) return found->second;
  return loaded.emplace(spec, load_character(spec == "builtin:" ? spec : shared_data(spec).string())).first->second;
}

}  // namespace marionette::testing
