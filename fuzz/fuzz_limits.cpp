// parse_joint_limits on arbitrary bytes, against the built-in character's skeleton. InputError is the expected
// way to fail; anything else (a crash, another exception, a sanitizer report, a stack overflow on deep nesting)
// is a bug. What parses must be consistent: one entry per joint, and every enabled axis finite with min <= max.
#include <cmath>
#include <cstdint>
#include <string_view>

#include "marionette/character/builtin.hpp"
#include "marionette/io/joint_limits_file.hpp"
#include "marionette/io/input_error.hpp"

#include "fuzz_bug.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace marionette;
  static const Character character = builtin_character();
  static const Skeleton& skeleton = character.skeleton;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const JointLimits limits = parse_joint_limits(skeleton, character.layout(), text, "fuzz.limits.json");
    if (limits.joints.size() != static_cast<std::size_t>(skeleton.joint_count())) fuzz_bug("not one entry per joint");
    for (const auto& axes : limits.joints)
      for (const AxisLimit& axis : axes)
        if (axis.enabled && !(std::isfinite(axis.min_degrees) && std::isfinite(axis.max_degrees) &&
                              axis.min_degrees <= axis.max_degrees))
          fuzz_bug("an enabled axis without finite bounds in order");
  } catch (const InputError&) {
  }
  return 0;
}
