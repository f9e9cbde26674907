#pragma once
// Joint limits (ik/joint_limits.hpp) as JSON, kept beside the character file (FILE.limits.json).
#include <filesystem>
#include <string>
#include <string_view>

#include "marionette/ik/joint_limits.hpp"
#include "marionette/skeleton/channel_layout.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

// {"joints": {"LeftForeArm": {"order": "ZXY", "axes": [{"enabled": true, "min": -150, "max": 0}, ...]}}}:
// only joints with an enabled axis are written, by name, so the file survives edits that renumber joints. The
// orders are the joints' editing_order under `layout` (the skeleton's BVH channels, or null).
std::string format_joint_limits(const Skeleton& skeleton, const ChannelLayout* layout, const JointLimits& limits);
// Throws InputError ("FILE: JSON.PATH: expected X, found Y") for malformed JSON, an unknown joint, a
// non-finite bound or min > max. A stored order that differs from the joint's editing order is an error too:
// the angles would mean something else.
JointLimits parse_joint_limits(const Skeleton& skeleton, const ChannelLayout* layout, std::string_view text,
                               std::string_view file);
JointLimits read_joint_limits(const Skeleton& skeleton, const ChannelLayout* layout, const std::filesystem::path& path);
// Atomic: a temporary file beside `path`, then a rename.
void write_joint_limits(const std::filesystem::path& path, const Skeleton& skeleton, const ChannelLayout* layout,
                        const JointLimits& limits);
// Where the app keeps a character's limits: "walk.bvh" -> "walk.bvh.limits.json"; "builtin:" ->
// ~/.config/marionette/builtin.limits.json (or under $XDG_CONFIG_HOME).
std::filesystem::path joint_limits_path(std::string_view character_source);

}  // namespace marionette
