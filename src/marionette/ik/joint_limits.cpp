#include "marionette/ik/joint_limits.hpp"

#include <cmath>
#include <cstdlib>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"

namespace marionette {
namespace {

using json = nlohmann::ordered_json;

[[noreturn]] void fail(std::string_view file, const std::string& path, std::string_view expected,
                       const json& found) {
  std::string shown = found.dump(-1, ' ', false, json::error_handler_t::replace);
  if (shown.size() > 40) shown = shown.substr(0, 37) + "...";
  throw InputError(fmt::format("{}: {}: expected {}, found {}", file, path, expected, shown));
}

double bound(std::string_view file, const std::string& path, const json& value) {
  if (!value.is_number()) fail(file, path, "a number of degrees", value);
  const double d = value.get<double>();
  if (!std::isfinite(d)) fail(file, path, "a finite number of degrees", value);
  return d;
}

}  // namespace

bool JointLimits::any_enabled() const {
  for (const auto& joint : joints)
    for (const AxisLimit& axis : joint)
      if (axis.enabled) return true;
  return false;
}

std::string format_joint_limits(const Skeleton& skeleton, const JointLimits& limits) {
  json by_name = json::object();
  const std::size_t n = std::min(limits.joints.size(), static_cast<std::size_t>(skeleton.joint_count()));
  for (std::size_t j = 0; j < n; ++j) {
    const auto& joint = limits.joints[j];
    if (!joint[0].enabled && !joint[1].enabled && !joint[2].enabled) continue;
    json axes = json::array();
    for (const AxisLimit& axis : joint)
      axes.push_back({{"enabled", axis.enabled}, {"min", axis.min_degrees}, {"max", axis.max_degrees}});
    const int index = static_cast<int>(j);
    by_name[skeleton.joint(index).name] = {{"order", editing_order(skeleton, index).name()}, {"axes", axes}};
  }
  const json out = {{"joints", by_name}};
  return out.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

JointLimits parse_joint_limits(const Skeleton& skeleton, std::string_view text, std::string_view file) {
  const json root = json::parse(text, nullptr, false);
  if (root.is_discarded()) throw InputError(fmt::format("{}: expected JSON, found text that does not parse", file));
  if (!root.is_object()) fail(file, "$", "an object", root);
  JointLimits limits(skeleton.joint_count());
  const auto joints = root.find("joints");
  if (joints == root.end()) return limits;
  if (!joints->is_object()) fail(file, "$.joints", "an object of joint names", *joints);
  for (const auto& [name, entry] : joints->items()) {
    const std::string path = fmt::format("$.joints[\"{}\"]", name);
    const std::optional<int> joint = skeleton.find(name);
    if (!joint) fail(file, path, "a joint of the skeleton", json(name));
    if (!entry.is_object()) fail(file, path, "an object", entry);
    if (const auto order = entry.find("order"); order != entry.end()) {
      const std::string expected = editing_order(skeleton, *joint).name();
      if (!order->is_string() || order->get<std::string>() != expected)
        fail(file, path + ".order", fmt::format("\"{}\", the joint's Euler order", expected), *order);
    }
    const auto axes = entry.find("axes");
    if (axes == entry.end() || !axes->is_array() || axes->size() != 3)
      fail(file, path + ".axes", "an array of 3 axis limits", axes == entry.end() ? json() : *axes);
    for (std::size_t k = 0; k < 3; ++k) {
      const json& axis = (*axes)[k];
      const std::string axis_path = fmt::format("{}.axes[{}]", path, k);
      if (!axis.is_object()) fail(file, axis_path, "an object", axis);
      AxisLimit& limit = limits.joints[static_cast<std::size_t>(*joint)][k];
      const auto enabled = axis.find("enabled");
      if (enabled != axis.end() && !enabled->is_boolean()) fail(file, axis_path + ".enabled", "true or false", *enabled);
      limit.enabled = enabled == axis.end() || enabled->get<bool>();
      if (const auto min = axis.find("min"); min != axis.end()) limit.min_degrees = bound(file, axis_path + ".min", *min);
      if (const auto max = axis.find("max"); max != axis.end()) limit.max_degrees = bound(file, axis_path + ".max", *max);
      if (limit.min_degrees > limit.max_degrees)
        fail(file, axis_path, fmt::format("min <= max"), json({limit.min_degrees, limit.max_degrees}));
    }
  }
  return limits;
}

JointLimits read_joint_limits(const Skeleton& skeleton, const std::filesystem::path& path) {
  return parse_joint_limits(skeleton, read_file(path, std::size_t{64} << 20), path.string());
}

void write_joint_limits(const std::filesystem::path& path, const Skeleton& skeleton, const JointLimits& limits) {
  write_file_atomically(path, format_joint_limits(skeleton, limits));
}

std::filesystem::path joint_limits_path(std::string_view character_source) {
  if (character_source.empty() || character_source == "builtin:") {
    if (const char* config = std::getenv("XDG_CONFIG_HOME"); config != nullptr && *config != '\0')
      return std::filesystem::path(config) / "marionette" / "builtin.limits.json";
    if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
      return std::filesystem::path(home) / ".config" / "marionette" / "builtin.limits.json";
    return "builtin.limits.json";
  }
  return std::filesystem::path(std::string(character_source) + ".limits.json");
}

}  // namespace marionette
