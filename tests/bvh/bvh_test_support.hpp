#pragma once
// Helpers shared by the BVH tests: parsing inline text, catching the reader's message, and comparing two
// parses exactly.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/bvh/bvh.hpp"
#include "marionette/io/input_error.hpp"
#include "support/input_error.hpp"

namespace marionette::testing {

// The message parse_bvh throws for `text`, with the "FILE:" prefix removed; "" when it parses.
inline std::string parse_error(std::string_view text, std::string_view file = "t.bvh") {
  const std::string what = testing::input_error_of([&] { parse_bvh(text, file); });
  if (what == testing::kNoError) return "";
  const std::string prefix = std::string(file) + ":";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : "(no file prefix) " + what;
}

inline std::vector<Channel> channel_list(std::initializer_list<Channel> c) { return c; }

inline bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// End sites grouped by parent, in their order within each parent: the order a BVH file can preserve (the
// writer puts each joint's end sites after its child joints, however the original interleaved them).
inline std::vector<EndSite> end_sites_by_parent(const Skeleton& s) {
  std::vector<EndSite> out;
  for (int j = 0; j < s.joint_count(); ++j)
    for (const EndSite& site : s.end_sites())
      if (site.parent == j) out.push_back(site);
  return out;
}

// Gtest assertion: same joints (names, parents, offsets bit for bit, channels), same end sites, same motion
// bit for bit.
inline ::testing::AssertionResult same_bvh(const BvhFile& a, const BvhFile& b) {
  const Skeleton& sa = a.skeleton;
  const Skeleton& sb = b.skeleton;
  if (sa.joint_count() != sb.joint_count())
    return ::testing::AssertionFailure() << "joint count " << sa.joint_count() << " vs " << sb.joint_count();
  if (a.motion.layout.joint_count() != sa.joint_count() || b.motion.layout.joint_count() != sb.joint_count())
    return ::testing::AssertionFailure() << "a channel layout does not fit its skeleton";
  for (int j = 0; j < sa.joint_count(); ++j) {
    const Joint& ja = sa.joint(j);
    const Joint& jb = sb.joint(j);
    const std::span<const Channel> ca = a.motion.layout.channels(j), cb = b.motion.layout.channels(j);
    if (ja.name != jb.name || ja.parent != jb.parent || !std::ranges::equal(ca, cb))
      return ::testing::AssertionFailure()
             << "joint " << j << " \"" << ja.name << "\" differs from \"" << jb.name << "\"";
    for (int i = 0; i < 3; ++i)
      if (!same_bits(ja.offset[i], jb.offset[i]))
        return ::testing::AssertionFailure()
               << "offset of joint " << ja.name << ": " << ja.offset.transpose() << " vs " << jb.offset.transpose();
  }
  const std::vector<EndSite> ea = end_sites_by_parent(sa), eb = end_sites_by_parent(sb);
  if (ea.size() != eb.size())
    return ::testing::AssertionFailure() << "end site count " << ea.size() << " vs " << eb.size();
  for (std::size_t s = 0; s < ea.size(); ++s) {
    bool same = ea[s].parent == eb[s].parent;
    for (int i = 0; i < 3; ++i) same = same && same_bits(ea[s].offset[i], eb[s].offset[i]);
    if (!same) return ::testing::AssertionFailure() << "end site " << s << " differs";
  }
  const ChannelClip& ma = a.motion;
  const ChannelClip& mb = b.motion;
  if (ma.frame_count != mb.frame_count || ma.channel_count() != mb.channel_count() ||
      !same_bits(ma.frame_time, mb.frame_time) || ma.values.size() != mb.values.size())
    return ::testing::AssertionFailure() << "motion header: frames " << ma.frame_count << " vs " << mb.frame_count
                                         << ", channels " << ma.channel_count() << " vs " << mb.channel_count()
                                         << ", frame time " << ma.frame_time << " vs " << mb.frame_time;
  for (std::size_t i = 0; i < ma.values.size(); ++i)
    if (!same_bits(ma.values[i], mb.values[i]))
      return ::testing::AssertionFailure() << "motion value " << i << ": " << ma.values[i] << " vs " << mb.values[i];
  return ::testing::AssertionSuccess();
}

}  // namespace marionette::testing
