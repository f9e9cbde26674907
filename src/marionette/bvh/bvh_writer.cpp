#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "marionette/bvh/bvh.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/unique_names.hpp"

namespace marionette {
namespace {

// Tabs for a nesting depth, capped: indentation is for people, and a very deep chain (the reader takes any
// depth) must not write tabs quadratic in its length.
int tabs(int depth) { return std::min(depth, 24); }

void append_offset(std::string& out, int depth, const Eigen::Vector3d& v) {
  fmt::format_to(std::back_inserter(out), "{:\t>{}}OFFSET {} {} {}\n", "", tabs(depth), v.x(), v.y(), v.z());
}

// Whether the reader reads `name` back as it is: it takes a joint name as the rest of its line, blanks
// around it left out, so a line break or another control character would end or change it.
bool writable_name(std::string_view name) {
  if (name.empty() || name.front() == ' ' || name.front() == '\t' || name.back() == ' ' || name.back() == '\t')
    return false;
  return std::none_of(name.begin(), name.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) == 0x7f;
  });
}

// Each joint's name as written: writable names as they are, others with '_' for each control character and
// each blank at either end, made unique against all the others.
std::vector<std::string> written_names(const Skeleton& skeleton, std::vector<std::string>* warnings) {
  UniqueNames taken;
  for (const Joint& joint : skeleton.joints())
    if (writable_name(joint.name)) taken.take(joint.name);
  std::vector<std::string> names;
  for (const Joint& joint : skeleton.joints()) {
    if (writable_name(joint.name)) {
      names.push_back(joint.name);
      continue;
    }
    std::string replaced = joint.name.empty() ? "_" : joint.name;
    for (char& c : replaced)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) == 0x7f) c = '_';
    for (std::size_t i = 0; i < replaced.size() && (replaced[i] == ' ' || replaced[i] == '\t'); ++i) replaced[i] = '_';
    for (std::size_t i = replaced.size(); i-- > 0 && (replaced[i] == ' ' || replaced[i] == '\t');) replaced[i] = '_';
    names.push_back(taken.take(replaced));
    if (warnings != nullptr)
      warnings->push_back(fmt::format(
          "warning: joint name {} cannot be written to BVH as it is; written as \"{}\"",
          nlohmann::json(joint.name).dump(-1, ' ', true, nlohmann::json::error_handler_t::replace), names.back()));
  }
  return names;
}

}  // namespace

std::string format_bvh(const Skeleton& skeleton, const ChannelClip& motion, std::vector<std::string>* warnings) {
  if (!motion.fits(skeleton))
    throw std::invalid_argument("format_bvh: the motion's channel layout does not match the skeleton");
  const int n = skeleton.joint_count();
  std::vector<std::vector<int>> sites_of(n);
  for (int s = 0; s < static_cast<int>(skeleton.end_sites().size()); ++s)
    sites_of[skeleton.end_sites()[s].parent].push_back(s);

  const std::vector<std::string> names = written_names(skeleton, warnings);
  std::string out = "HIERARCHY\n";
  // Joints are stored in depth-first order, so a joint's body closes when the next joint is not its
  // descendant: close up to the next joint's parent.
  std::vector<int> open;
  auto close_until = [&](int parent) {
    while (!open.empty() && open.back() != parent) {
      const int j = open.back();
      const int depth = static_cast<int>(open.size());
      for (int s : sites_of[j]) {
        fmt::format_to(std::back_inserter(out), "{:\t>{}}End Site\n{:\t>{}}{{\n", "", tabs(depth), "", tabs(depth));
        append_offset(out, depth + 1, skeleton.end_sites()[s].offset);
        fmt::format_to(std::back_inserter(out), "{:\t>{}}}}\n", "", tabs(depth));
      }
      open.pop_back();
      fmt::format_to(std::back_inserter(out), "{:\t>{}}}}\n", "", tabs(depth - 1));
    }
  };
  for (int j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joint(j);
    close_until(joint.parent);
    const int depth = static_cast<int>(open.size());
    // The reader takes a name's trailing "{" for the brace, so such a name gets its brace on the same line.
    const std::string_view keyword = joint.parent < 0 ? "ROOT" : "JOINT";
    const std::string& name = names[static_cast<std::size_t>(j)];
    if (name.back() == '{')
      fmt::format_to(std::back_inserter(out), "{:\t>{}}{} {} {{\n", "", tabs(depth), keyword, name);
    else
      fmt::format_to(std::back_inserter(out), "{:\t>{}}{} {}\n{:\t>{}}{{\n", "", tabs(depth), keyword, name, "",
                     tabs(depth));
    append_offset(out, depth + 1, joint.offset);
    const std::span<const Channel> channels = motion.layout.channels(j);
    fmt::format_to(std::back_inserter(out), "{:\t>{}}CHANNELS {}", "", tabs(depth + 1), channels.size());
    for (Channel c : channels) fmt::format_to(std::back_inserter(out), " {}", channel_name(c));
    out += '\n';
    open.push_back(j);
  }
  close_until(-1);

  fmt::format_to(std::back_inserter(out), "MOTION\nFrames: {}\nFrame Time: {}\n", motion.frame_count,
                 motion.frame_time);
  for (int f = 0; f < motion.frame_count; ++f) {
    const auto row = motion.frame(f);
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c > 0) out += ' ';
      fmt::format_to(std::back_inserter(out), "{}", row[c]);
    }
    out += '\n';
  }
  return out;
}

void write_bvh(const std::filesystem::path& path, const Skeleton& skeleton, const ChannelClip& motion,
               std::vector<std::string>* warnings) {
  write_file_atomically(path, format_bvh(skeleton, motion, warnings));
}

}  // namespace marionette
