#pragma once
// BVH (Biovision Hierarchy) reading and writing.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "marionette/animation/channel_clip.hpp"
#include "marionette/animation/keys.hpp"
#include "marionette/skeleton/channel_layout.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

struct BvhFile {
  Skeleton skeleton;
  ChannelClip motion;                 // with the file's channel layout (motion.layout)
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

// Pose keys as BVH (bvh_export.cpp).
// The motion-row values (degrees and file units) for `pose` on `layout`'s channels, each Euler angle
// triple in the joint's own channel order and, given the previous row, the solution and turn nearest to it,
// so that a sampled turn stays continuous. Joints whose rotation channels form no Euler order get the
// angles of their nearest rotation about the axes they have (exact when the pose only uses those axes).
std::vector<double> channels_from_pose(const ChannelLayout& layout, const Pose& pose,
                                       std::span<const double> previous_row = {});

// The skeleton to write keys to as BVH: rest rotations are folded into the channels (BVH has none; the keys'
// poses hold the whole rotation) and rest scales are dropped.
Skeleton bvh_export_skeleton(const Skeleton& skeleton);
// The channels to write the keys to as BVH, given the skeleton's own layout where it has one (BVH; none for
// glTF, FBX, COLLADA): each joint keeps its channels when its rotation channels form an Euler order, else gets
// rotations in its editing_order (X, Y, Z); a joint whose translation the keys move (every root) gets Xposition
// Yposition Zposition in front unless it has all three.
ChannelLayout bvh_export_layout(const Skeleton& skeleton, const ChannelLayout* layout, const RawPoseKeys& keys);

// Sampled every 1/fps seconds from 0 to the last whole frame at or before keys.duration() (BVH frames are
// evenly spaced), on `export_layout` (see bvh_export_layout), angles continuous from frame to frame. Throws as
// baked_frame_count (animation/bake.hpp) does.
ChannelClip keys_to_channel_clip(const Skeleton& skeleton, const RawPoseKeys& keys, const ChannelLayout& export_layout,
                                 double fps);

}  // namespace marionette
