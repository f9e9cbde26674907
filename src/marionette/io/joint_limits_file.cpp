#include "marionette/io/joint_limits_file.hpp"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/json_input.hpp"

namespace marionette {
namespace {

using json = nlohmann::json;

double bound(const JsonReader& r, const std::string& path, const json& value) {
  if (!value.is_number()) r.fail(path, "a number of degrees", describe_json(value));
  const double d = value.get<double>();
  if (!std::isfinite(d)) r.fail(path, "a finite number of degrees", describe_json(value));
  return d;
}

}  // namespace

std::string format_joint_limits(const Skeleton& skeleton, const ChannelLayout* layout, const JointLimits& limits) {
  nlohmann::ordered_json by_name = nlohmann::ordered_json::object();
  const std::size_t n = std::min(limits.joints.size(), static_cast<std::size_t>(skeleton.joint_count()));
  for (std::size_t j = 0; j < n; ++j) {
    const auto& joint = limits.joints[j];
    if (!joint[0].enabled && !joint[1].enabled && !joint[2].enabled) continue;
    nlohmann::ordered_json axes = nlohmann::ordered_json::array();
    for (const AxisLimit& axis : joint)
      axes.push_back({{"enabled", axis.enabled}, {"min", axis.min_degrees}, {"max", axis.max_degrees}});
    const int index = static_cast<int>(j);
    by_name[skeleton.joint(index).name] = {{"order", editing_order(layout, index).name()}, {"axes", axes}};
  }
  const nlohmann::ordered_json out = {{"joints", by_name}};
  return out.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

JointLimits parse_joint_limits(const Skeleton& skeleton, const ChannelLayout* layout, std::string_view text,
                               std::string_view file) {
  const JsonReader r{std::string(file)};
  const json root = parse_json_text(text, r.file());
  if (!root.is_object()) r.fail("$", "an object", describe_json(root));
  JointLimits limits(skeleton.joint_count());
  const auto joints = root.find("joints");
  if (joints == root.end()) return limits;
  if (!joints->is_object()) r.fail("$.joints", "an object of joint names", describe_json(*joints));
  for (const auto& [name, entry] : joints->items()) {
    const std::string path = fmt::format("$.joints[\"{}\"]", name);
    const std::optional<int> joint = skeleton.find(name);
    if (!joint) r.fail(path, "a joint of the skeleton", describe_json(json(name)));
    if (!entry.is_object()) r.fail(path, "an object", describe_json(entry));
    if (const auto order = entry.find("order"); order != entry.end()) {
      const std::string expected = editing_order(layout, *joint).name();
      if (!order->is_string() || order->get<std::string>() != expected)
        r.fail(path + ".order", fmt::format("\"{}\", the joint's Euler order", expected), describe_json(*order));
    }
    const auto axes = entry.find("axes");
    if (axes == entry.end() || !axes->is_array() || axes->size() != 3)
      r.fail(path + ".axes", "an array of 3 axis limits", describe_json(axes == entry.end() ? json() : *axes));
    for (std::size_t k = 0; k < 3; ++k) {
      const json& axis = (*axes)[k];
      const std::string axis_path = fmt::format("{}.axes[{}]", path, k);
      if (!axis.is_object()) r.fail(axis_path, "an object", describe_json(axis));
      AxisLimit& limit = limits.joints[static_cast<std::size_t>(*joint)][k];
      const auto enabled = axis.find("enabled");
      if (enabled != axis.end() && !enabled->is_boolean())
        r.fail(axis_path + ".enabled", "true or false", describe_json(*enabled));
      limit.enabled = enabled == axis.end() || enabled->get<bool>();
      if (const auto min = axis.find("min"); min != axis.end()) limit.min_degrees = bound(r, axis_path + ".min", *min);
      if (const auto max = axis.find("max"); max != axis.end()) limit.max_degrees = bound(r, axis_path + ".max", *max);
      if (limit.min_degrees > limit.max_degrees)
        r.fail(axis_path, fmt::format("min <= max"), describe_json(json({limit.min_degrees, limit.max_degrees})));
    }
  }
  return limits;
}

JointLimits read_joint_limits(const Skeleton& skeleton, const ChannelLayout* layout,
                              const std::filesystem::path& path) {
  return parse_joint_limits(skeleton, layout, read_file(path, std::size_t{64} << 20), path.string());
}

void write_joint_limits(const std::filesystem::path& path, const Skeleton& skeleton, const ChannelLayout* layout,
                        const JointLimits& limits) {
  write_file_atomically(path, format_joint_limits(skeleton, layout, limits));
}

std::filesystem::path joint_limits_path(std::string_view character_source) {
  return character_settings_path(character_source, ".limits.json");
}

}  // namespace marionette
