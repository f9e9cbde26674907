#include "marionette/skeleton/skeleton.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace marionette {

int Skeleton::add_joint(Joint joint) {
  if (joint.parent < -1 || joint.parent >= joint_count())
    throw std::invalid_argument(
        fmt::format("joint '{}' has parent {} of {} joints", joint.name, joint.parent, joint_count()));
  const int index = joint_count();
  if (!index_by_name_.emplace(joint.name, index).second)
    throw std::invalid_argument(fmt::format("joint name '{}' is used twice", joint.name));
  parents_.push_back(joint.parent);
  joints_.push_back(std::move(joint));
  return index;
}

void Skeleton::add_end_site(EndSite site) {
  if (site.parent < 0 || site.parent >= joint_count())
    throw std::invalid_argument(fmt::format("end site has parent {} of {} joints", site.parent, joint_count()));
  end_sites_.push_back(site);
}

std::optional<int> Skeleton::find(std::string_view name) const {
  const auto it = index_by_name_.find(std::string(name));
  if (it == index_by_name_.end()) return std::nullopt;
  return it->second;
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

}  // namespace marionette
