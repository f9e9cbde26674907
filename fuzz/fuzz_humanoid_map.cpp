// parse_humanoid_map on arbitrary bytes, against the built-in character's skeleton. InputError is the expected
// way to fail; anything else (a crash, another exception, a sanitizer report) is a bug. What parses must be a
// valid map that formats and reads back to itself, and one with every core role must retarget the walk's
// first frame without failing, however oddly its joints are placed.
#include <cstdint>
#include <string_view>

#include "marionette/character/builtin.hpp"
#include "marionette/io/humanoid_map_file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/retarget/retarget_job.hpp"

#include "fuzz_bug.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace marionette;
  static const Character character = builtin_character();
  static const Skeleton& skeleton = character.skeleton;
  static const Pose rest = rest_pose(skeleton);
  static const HumanoidMap detected = detect_humanoid_map(skeleton, rest).map;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const HumanoidMap map = parse_humanoid_map(skeleton, text, "fuzz.humanoid.json");
    if (!validate_humanoid_map(skeleton, map).empty()) fuzz_bug("a map that parses but is not valid");
    if (parse_humanoid_map(skeleton, format_humanoid_map(skeleton, map), "again.json").roles != map.roles)
      fuzz_bug("a map that does not read back as written");
    if (!map.missing_core_roles().empty()) return 0;
    const RetargetRig rig = build_retarget_rig({&skeleton, &detected, &rest}, {&skeleton, &map, &rest});
    Pose source(skeleton.joint_count()), out;
    ClipPlayer(skeleton, character.clips.front()).sample(0.3, WrapMode::Clamp, source);
    RetargetWorkspace workspace;
    const std::array<FootPlant, 2> plants{FootPlant{true, Eigen::Vector3d(10, 0, 5)}, FootPlant{}};
    if (!RetargetJob{&rig, &source, plants, &workspace, &out}.run()) fuzz_bug("the job refused buffers that fit");
  } catch (const InputError&) {
  }
  return 0;
}
