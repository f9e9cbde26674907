#pragma once
// BVH (Biovision Hierarchy) reading and writing.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "marionette/animation/channel_clip.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

struct BvhFile {
  Skeleton skeleton;
  ChannelClip motion;
  std::vector<std::string> warnings;  // "FILE:LINE:COL: warning: ..."
};

// Parses BVH text. `file` names it in messages. Throws InputError ("FILE:LINE:COL: expected X, found Y").
//  - Roots are "ROOT" (or "JOINT" at the top level); a "JOINT Site" with no channels and no children is an
//    End Site; a repeated joint name gets a "_2", "_3", ... suffix and a warning.
//  - More motion rows than "Frames:" declares: the declared number is read, with a warning.
BvhFile parse_bvh(std::string_view text, std::string_view file);
BvhFile read_bvh(const std::filesystem::path& path);

// BVH text that parse_bvh reads back to the same hierarchy, channel orders and motion (values written in
// shortest round-trip form). A joint name that the reader would not read back (a line break or another
// control character in it, blanks at its ends, none at all: glTF and FBX names may be anything) is written
// with '_' for those characters, kept unique, with a warning in `warnings` where given.
std::string format_bvh(const Skeleton& skeleton, const ChannelClip& motion,
                       std::vector<std::string>* warnings = nullptr);
// Writes atomically: a temporary file beside `path`, then a rename.
void write_bvh(const std::filesystem::path& path, const Skeleton& skeleton, const ChannelClip& motion,
               std::vector<std::string>* warnings = nullptr);

}  // namespace marionette
