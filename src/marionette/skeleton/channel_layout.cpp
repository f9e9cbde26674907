#include "marionette/skeleton/channel_layout.hpp"

#include <array>
#include <stdexcept>

#include <fmt/format.h>

namespace marionette {

namespace {
constexpr std::array<std::string_view, 6> kChannelNames = {"Xposition", "Yposition", "Zposition",
                                                           "Xrotation", "Yrotation", "Zrotation"};
}

std::string_view channel_name(Channel c) { return kChannelNames[static_cast<int>(c)]; }

std::optional<Channel> parse_channel(std::string_view name) {
  for (std::size_t i = 0; i < kChannelNames.size(); ++i)
    if (name == kChannelNames[i]) return static_cast<Channel>(i);
  return std::nullopt;
}

ChannelLayout::ChannelLayout(const std::vector<std::vector<Channel>>& per_joint) {
  for (const std::vector<Channel>& channels : per_joint) add_joint(channels);
}

int ChannelLayout::add_joint(std::vector<Channel> channels) {
  if (channels.size() > 6)
    throw std::invalid_argument(fmt::format("joint {} has {} channels, at most 6", joint_count(), channels.size()));
  offsets_.push_back(channel_count());
  channels_.insert(channels_.end(), channels.begin(), channels.end());
  return joint_count() - 1;
}

std::span<const Channel> ChannelLayout::channels(int joint) const {
  const auto first = static_cast<std::size_t>(offsets_[joint]);
  const auto last = joint + 1 < joint_count() ? static_cast<std::size_t>(offsets_[joint + 1]) : channels_.size();
  return std::span<const Channel>(channels_).subspan(first, last - first);
}

std::vector<Axis> ChannelLayout::rotation_axes(int joint) const {
  std::vector<Axis> axes;
  for (Channel c : channels(joint))
    if (is_rotation(c)) axes.push_back(channel_axis(c));
  return axes;
}

std::optional<EulerOrder> ChannelLayout::euler_order(int joint) const {
  const std::vector<Axis> axes = rotation_axes(joint);
  if (axes.size() != 3 || axes[0] == axes[1] || axes[1] == axes[2]) return std::nullopt;
  return EulerOrder{{axes[0], axes[1], axes[2]}};
}

EulerOrder editing_order(const ChannelLayout* layout, int joint) {
  const std::optional<EulerOrder> order = layout != nullptr ? layout->euler_order(joint) : std::nullopt;
  return order.value_or(EulerOrder{{Axis::X, Axis::Y, Axis::Z}});
}

}  // namespace marionette
