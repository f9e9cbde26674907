// Robustness: every pair of the character and clip files in ../shared/data that load (BVH, glTF, FBX,
// COLLADA, one file of each Bandai folder since the rest share its rig) and the built-in character, as source
// and target. Retargeting a short section of the source's first clip either gives finite poses of the target
// or refuses with an error that names every core role the map misses; nothing else throws or crashes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/character/builtin.hpp"
#include "marionette/io/humanoid_map_file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/retarget/retarget_clip.hpp"
#include "support/sanitizer.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;

// The frames retargeted per pair, from the clip's start.
constexpr int kSectionFrames = 30;

// The files the pairs are made of: the built-in character, then the shared data's by path.
std::vector<std::string> character_files() {
  std::vector<std::string> files;
  std::map<fs::path, bool> bandai_folder_taken;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(testing::shared_data_dir())) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".bvh" && ext != ".gltf" && ext != ".glb" && ext != ".fbx" && ext != ".dae"))
      continue;
    files.push_back(e.path().string());
  }
  std::ranges::sort(files);
  std::erase_if(files, [&](const std::string& file) {
    const fs::path folder = fs::path(file).parent_path();
    if (!folder.filename().string().starts_with("bandai")) return false;
    return std::exchange(bandai_folder_taken[folder], true);
  });
  files.insert(files.begin(), "builtin:");
  return files;
}

// A loaded file with its map, or why it has none.
struct Loaded {
  Character character;
  std::optional<MappedHumanoid> mapped;
  std::string refusal;  // the map's error
};

bool finite(const Pose& pose) {
  for (const Eigen::Quaterniond& q : pose.rotations)
    if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-6) return false;
  for (const Eigen::Vector3d& t : pose.translations)
    if (!t.allFinite()) return false;
  return true;
}

TEST(RetargetEveryPair, SucceedsOrNamesTheMissingRoles) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const auto start = std::chrono::steady_clock::now();
  std::vector<Loaded> loaded;
  for (const std::string& file : character_files()) {
    try {
      loaded.push_back({file == "builtin:" ? builtin_character() : load_character(file), std::nullopt, ""});
    } catch (const InputError& e) {
      std::printf("not loaded: %s\n", e.what());  // a file this toolkit refuses is no pair to retarget
      continue;
    }
    Loaded& l = loaded.back();
    const Character& c = l.character;
    try {
      l.mapped = map_humanoid(c.skeleton, c.clips.empty() ? nullptr : &c.clips.front(), std::nullopt, "", c.source);
    } catch (const InputError& e) {
      l.refusal = e.what();
      // The error lists what the detection left empty, each core role by name.
      const HumanoidMap found =
          find_humanoid_reference(c.skeleton, c.clips.empty() ? nullptr : &c.clips.front(), std::nullopt).detection.map;
      ASSERT_FALSE(found.missing_core_roles().empty()) << l.refusal;
      EXPECT_NE(l.refusal.find(c.source + ": expected a humanoid skeleton, found no "), std::string::npos) << l.refusal;
      for (HumanoidRole role : found.missing_core_roles())
        EXPECT_NE(l.refusal.find(humanoid_role_name(role)), std::string::npos) << l.refusal;
    }
  }
  ASSERT_GE(loaded.size(), 20u);

  int retargeted = 0, refused = 0, without_clip = 0;
  for (const Loaded& source : loaded) {
    for (const Loaded& target : loaded) {
      SCOPED_TRACE(source.character.source + " onto " + target.character.source);
      if (source.character.clips.empty()) {
        ++without_clip;
        continue;
      }
      if (!source.mapped || !target.mapped) {
        ++refused;
        continue;
      }
      const Character &from = source.character, &to = target.character;
      const Clip& clip = from.clips.front();
      const RetargetRig rig =
          build_retarget_rig({&from.skeleton, &source.mapped->map, &source.mapped->reference.pose, from.layout()},
                             {&to.skeleton, &target.mapped->map, &target.mapped->reference.pose, to.layout()});
      const double fps = clip.channels() ? 1.0 / clip.channels()->frame_time : 30.0;
      RetargetPlayer player(rig, clip, {.fps = fps, .plant_feet = true});
      Pose pose;
      for (int f = 0; f < std::min(player.frame_count(), kSectionFrames); ++f) {
        player.sample(f / fps, pose);
        ASSERT_EQ(pose.joint_count(), to.skeleton.joint_count());
        ASSERT_TRUE(finite(pose)) << "frame " << f;
      }
      ++retargeted;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "figure: %zu files, %d pairs retargeted, %d refused (not humanoid), %d sources without a clip, %.1f s%s\n",
      loaded.size(), retargeted, refused, without_clip, seconds,
      testing::kAddressSanitizer ? " (AddressSanitizer)" : "");
  EXPECT_GT(retargeted, 100);
  EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace marionette
