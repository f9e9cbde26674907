#pragma once
// Names made unique as a file gives them, as every reader here does it (BVH joints, glTF and assimp nodes): a
// name already taken becomes NAME_2, NAME_3, ..., the first of those not taken.
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

namespace marionette {

class UniqueNames {
 public:
  // `name` when it is not taken yet, else NAME_N for the smallest N >= 2 not taken; the result is taken from
  // then on. Linear time over all calls: each name's next suffix only grows, since taken names stay taken
  // (20 000 joints called "j" are j, j_2, ..., j_20000 in one pass, not 200 million lookups).
  std::string take(std::string_view name);
  bool taken(std::string_view name) const { return taken_.contains(std::string(name)); }
  // Makes `name` free again (a BVH joint that turns out to be an End Site gives its name back). Suffix
  // counters do not go back: a later repeat continues after the suffixes already handed out.
  void release(std::string_view name) { taken_.erase(std::string(name)); }

 private:
  std::unordered_set<std::string> taken_;
  std::unordered_map<std::string, int> next_suffix_;  // by name: where the search for NAME_N resumes
};

}  // namespace marionette
