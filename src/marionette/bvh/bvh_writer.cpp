#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "marionette/bvh/bvh.hpp"
#include "marionette/io/file.hpp"

namespace marionette {
namespace {

// Tabs for a nesting depth, capped: indentation is for people, and a very deep chain (the reader takes any
// depth) must not write tabs quadratic in its length.
int tabs(int depth) { return std::min(depth, 24); }

void append_offset(std::string& out, int depth, const Eigen::Vector3d& v) {
  fmt::format_to(std::back_inserter(out), "{:\t>{}}OFFSET {} {} {}\n", "", tabs(depth), v.x(), v.y(), v.z());
}

}  // namespace

std::string format_bvh(const Skeleton& skeleton, const ChannelClip& motion) {
  if (motion.channel_count != skeleton.channel_count() ||
      motion.values.size() != static_cast<std::size_t>(motion.frame_count) * motion.channel_count)
    throw std::invalid_argument("format_bvh: the motion does not match the skeleton's channels");
  const int n = skeleton.joint_count();
  std::vector<std::vector<int>> sites_of(n);
  for (int s = 0; s < static_cast<int>(skeleton.end_sites().size()); ++s)
    sites_of[skeleton.end_sites()[s].parent].push_back(s);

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
    if (!joint.name.empty() && joint.name.back() == '{')
      fmt::format_to(std::back_inserter(out), "{:\t>{}}{} {} {{\n", "", tabs(depth), keyword, joint.name);
    else
      fmt::format_to(std::back_inserter(out), "{:\t>{}}{} {}\n{:\t>{}}{{\n", "", tabs(depth), keyword, joint.name, "",
                     tabs(depth));
    append_offset(out, depth + 1, joint.offset);
    fmt::format_to(std::back_inserter(out), "{:\t>{}}CHANNELS {}", "", tabs(depth + 1), joint.channels.size());
    for (Channel c : joint.channels) fmt::format_to(std::back_inserter(out), " {}", channel_name(c));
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

void write_bvh(const std::filesystem::path& path, const Skeleton& skeleton, const ChannelClip& motion) {
  write_file_atomically(path, format_bvh(skeleton, motion));
}

}  // namespace marionette
