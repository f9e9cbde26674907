// parse_bvh on arbitrary bytes. InputError is the expected way to fail; anything else (a crash, another
// exception, a sanitizer report) is a bug. What parses must also survive format_bvh: the text written reads
// back to the same skeleton and motion, without warnings, and writes the same text again; and it must build a
// ChannelAnimation that samples and poses.
#include <bit>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "marionette/animation/channel_animation.hpp"
#include "marionette/animation/sampling.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/skeleton/local_to_model.hpp"

#include "fuzz_bug.hpp"

namespace {

using namespace marionette;

bool same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool same(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return same(a.x(), b.x()) && same(a.y(), b.y()) && same(a.z(), b.z());
}

// End sites by parent: the writer lists a joint's end sites after its child joints, whatever the original order.
std::vector<EndSite> end_sites_by_parent(const Skeleton& s) {
  std::vector<EndSite> out;
  for (int j = 0; j < s.joint_count(); ++j)
    for (const EndSite& e : s.end_sites())
      if (e.parent == j) out.push_back(e);
  return out;
}

// `names_exact`: the writer wrote every name as it is (it replaces control characters and blanks at the ends,
// with a warning, since the reader could not read them back).
void check_equal(const BvhFile& a, const BvhFile& b, bool names_exact) {
  if (a.skeleton.joint_count() != b.skeleton.joint_count()) fuzz_bug("joint count changed on the round trip");
  if (a.motion.layout != b.motion.layout) fuzz_bug("channels changed on the round trip");
  for (int j = 0; j < a.skeleton.joint_count(); ++j) {
    const Joint& x = a.skeleton.joint(j);
    const Joint& y = b.skeleton.joint(j);
    if ((names_exact && x.name != y.name) || x.parent != y.parent || !same(x.offset, y.offset))
      fuzz_bug("joint changed on the round trip:", x.name);
  }
  const std::vector<EndSite> ea = end_sites_by_parent(a.skeleton), eb = end_sites_by_parent(b.skeleton);
  if (ea.size() != eb.size()) fuzz_bug("end site count changed on the round trip");
  for (std::size_t i = 0; i < ea.size(); ++i)
    if (ea[i].parent != eb[i].parent || !same(ea[i].offset, eb[i].offset))
      fuzz_bug("end site changed on the round trip");
  const ChannelClip& m = a.motion;
  const ChannelClip& n = b.motion;
  if (m.frame_count != n.frame_count || m.channel_count() != n.channel_count() || !same(m.frame_time, n.frame_time) ||
      m.values.size() != n.values.size())
    fuzz_bug("motion header changed on the round trip");
  for (std::size_t i = 0; i < m.values.size(); ++i)
    if (!same(m.values[i], n.values[i])) fuzz_bug("motion value changed on the round trip");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  BvhFile first;
  try {
    first = parse_bvh(text, "fuzz.bvh");
  } catch (const InputError&) {
    return 0;
  }
  const Skeleton& s = first.skeleton;
  if (!first.motion.fits(s)) fuzz_bug("the motion does not match the skeleton");

  std::vector<std::string> write_warnings;
  const std::string written = format_bvh(s, first.motion, &write_warnings);
  BvhFile second;
  try {
    second = parse_bvh(written, "written.bvh");
  } catch (const InputError& e) {
    fuzz_bug("the written text does not parse:", e.what());
  }
  check_equal(first, second, write_warnings.empty());
  if (!second.warnings.empty()) fuzz_bug("the written text reads with a warning:", second.warnings[0]);
  if (format_bvh(second.skeleton, second.motion) != written) fuzz_bug("writing the read-back text changes it");

  // The runtime form, sampled between and at frames, and posed.
  if (first.motion.frame_count > 0) {
    const ChannelAnimation animation = ChannelAnimationBuilder{}(s, first.motion);
    Pose pose(s.joint_count());
    std::vector<Transform> model(s.joint_count());
    for (const double t : {0.0, 0.5 * first.motion.frame_time, first.motion.duration()}) {
      if (!ChannelSamplingJob{&animation, t, WrapMode::Clamp, &pose}.run()) fuzz_bug("sampling failed");
      if (!LocalToModelJob{&s, &pose, Transform::Identity(), model}.run()) fuzz_bug("posing failed");
    }
  }
  return 0;
}
