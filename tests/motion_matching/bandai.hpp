#pragma once
// A few clips of ../shared/data's Bandai database (one 22-joint rig, Y up, centimetres), loaded once.
#include <filesystem>
#include <string>
#include <vector>

#include "marionette/character/character.hpp"
#include "marionette/motion_matching/motion_database.hpp"
#include "support/shared_data.hpp"

namespace marionette::testing {

struct BandaiClips {
  std::vector<Character> characters;
  std::vector<DatabaseClip> clips;
};

// Paths relative to ../shared/data/bvh; the characters stay put so that the clips' pointers hold.
inline BandaiClips load_bandai(const std::vector<std::string>& relative) {
  BandaiClips out;
  out.characters.reserve(relative.size());
  for (const std::string& r : relative) {
    const std::filesystem::path path = shared_data("bvh/" + r);
    out.characters.push_back(load_character(path.string()));
  }
  for (std::size_t i = 0; i < relative.size(); ++i)
    out.clips.push_back({std::filesystem::path(relative[i]).stem().string(), &out.characters[i].skeleton,
                         &out.characters[i].clips.front()});
  return out;
}

inline const std::vector<std::string> kBandaiSample = {
    "bandai-locomotion/dataset-2_walk_normal_001.bvh",           "bandai-locomotion/dataset-2_run_normal_001.bvh",
    "bandai-locomotion/dataset-2_walk-turn-left_normal_001.bvh", "bandai-styles/dataset-1_walk-left_old_001.bvh",
    "bandai-styles/dataset-1_walk-back_normal_001.bvh",          "bandai-standing/dataset-1_bow_normal_001.bvh"};

}  // namespace marionette::testing
