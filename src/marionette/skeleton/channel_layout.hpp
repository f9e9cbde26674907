#pragma once
// How a BVH motion row lays out a skeleton's joints: per joint, its channels in the order a row lists them.
// A skeleton from glTF, FBX or COLLADA has none; a BVH file's skeleton has the one its HIERARCHY declares,
// carried by its motion (ChannelClip) and by the character read from it.
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "marionette/math/euler.hpp"

namespace marionette {

enum class Channel : std::uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

inline bool is_rotation(Channel c) { return c >= Channel::Xrotation; }
inline Axis channel_axis(Channel c) { return static_cast<Axis>(static_cast<int>(c) % 3); }
std::string_view channel_name(Channel c);
std::optional<Channel> parse_channel(std::string_view name);

class ChannelLayout {
 public:
  ChannelLayout() = default;
  // One list of channels per joint, in joint order. Throws std::invalid_argument for more than 6 on a joint.
  explicit ChannelLayout(const std::vector<std::vector<Channel>>& per_joint);

  // Appends the next joint's channels (at most 6: throws std::invalid_argument otherwise); returns its index.
  int add_joint(std::vector<Channel> channels);

  int joint_count() const { return static_cast<int>(offsets_.size()); }
  // Motion-row layout: joint i's values start at offset(i); a row holds channel_count() values.
  int channel_count() const { return static_cast<int>(channels_.size()); }
  int offset(int joint) const { return offsets_[joint]; }
  std::span<const Channel> channels(int joint) const;
  // The joint's rotation axes in channel order (any count), and its Euler order when it has exactly
  // three rotation channels that form one of the 12 orders.
  std::vector<Axis> rotation_axes(int joint) const;
  std::optional<EulerOrder> euler_order(int joint) const;

  friend bool operator==(const ChannelLayout&, const ChannelLayout&) = default;

 private:
  std::vector<Channel> channels_;  // every joint's, one after the other
  std::vector<int> offsets_;       // into channels_, per joint
};

// The Euler order in which a joint's rotation is edited (the app's overrides, inverse kinematics, projects):
// its rotation channels' order where `layout` gives one (BVH), else XYZ (no layout: glTF, FBX, COLLADA).
EulerOrder editing_order(const ChannelLayout* layout, int joint);

}  // namespace marionette
