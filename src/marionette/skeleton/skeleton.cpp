#include "marionette/skeleton/skeleton.hpp"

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

int Skeleton::add_joint(Joint joint) {
  if (joint.parent < -1 || joint.parent >= joint_count())
    throw std::invalid_argument(
        fmt::format("joint '{}' has parent {} of {} joints", joint.name, joint.parent, joint_count()));
  if (joint.channels.size() > 6)
    throw std::invalid_argument(
        fmt::format("joint '{}' has {} channels, at most 6", joint.name, joint.channels.size()));
  const int index = joint_count();
  if (!index_by_name_.emplace(joint.name, index).second)
    throw std::invalid_argument(fmt::format("joint name '{}' is used twice", joint.name));
  parents_.push_back(joint.parent);
  channel_offsets_.push_back(channel_count_);
  channel_count_ += static_cast<int>(joint.channels.size());
  joints_.push_back(std::move(joint));
  return index;
}

void Skeleton::add_end_site(EndSite site) {
  if (site.parent < 0 || site.parent >= joint_count())
    throw std::invalid_argument(fmt::format("end site has parent {} of {} joints", site.parent, joint_count()));
  end_sites_.push_back(site);
}

void Skeleton::pop_joint() {
  const int last = joint_count() - 1;
  if (last < 0) throw std::logic_error("pop_joint on an empty skeleton");
  if (!end_sites_.empty() && end_sites_.back().parent == last)
    throw std::logic_error("pop_joint on a joint with an end site");
  index_by_name_.erase(joints_.back().name);
  channel_count_ -= static_cast<int>(joints_.back().channels.size());
  channel_offsets_.pop_back();
  parents_.pop_back();
  joints_.pop_back();
}

std::optional<int> Skeleton::find(std::string_view name) const {
  const auto it = index_by_name_.find(std::string(name));
  if (it == index_by_name_.end()) return std::nullopt;
  return it->second;
}

std::vector<Axis> Skeleton::rotation_axes(int joint) const {
  std::vector<Axis> axes;
  for (Channel c : joints_[joint].channels)
    if (is_rotation(c)) axes.push_back(channel_axis(c));
  return axes;
}

std::optional<EulerOrder> Skeleton::euler_order(int joint) const {
  const std::vector<Axis> axes = rotation_axes(joint);
  if (axes.size() != 3 || axes[0] == axes[1] || axes[1] == axes[2]) return std::nullopt;
  return EulerOrder{{axes[0], axes[1], axes[2]}};
}

std::vector<int> Skeleton::roots() const {
  std::vector<int> result;
  for (int i = 0; i < joint_count(); ++i)
    if (joints_[i].parent < 0) result.push_back(i);
  return result;
}

}  // namespace marionette

namespace marionette {

std::vector<HierarchyItem> file_order(const Skeleton& skeleton) {
  const int n = skeleton.joint_count();
  std::vector<std::vector<int>> sites_of(n);
  for (int s = 0; s < static_cast<int>(skeleton.end_sites().size()); ++s)
    sites_of[skeleton.end_sites()[s].parent].push_back(s);
  std::vector<HierarchyItem> items;
  std::vector<int> open;
  auto close_until = [&](int parent) {
    while (!open.empty() && open.back() != parent) {
      for (int s : sites_of[open.back()]) items.push_back({true, s});
      open.pop_back();
    }
  };
  for (int j = 0; j < n; ++j) {
    close_until(skeleton.joint(j).parent);
    items.push_back({false, j});
    open.push_back(j);
  }
  close_until(-1);
  return items;
}

std::string end_site_name(const Skeleton& skeleton, int end_site) {
  return skeleton.joint(skeleton.end_sites()[end_site].parent).name + "_End";
}

EulerOrder editing_order(const Skeleton& skeleton, int joint) {
  return skeleton.euler_order(joint).value_or(EulerOrder{{Axis::X, Axis::Y, Axis::Z}});
}

}  // namespace marionette
