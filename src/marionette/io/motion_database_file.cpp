#include "marionette/io/motion_database_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/motion_database_generated.h"

namespace marionette {
namespace {

constexpr std::string_view kMagic = "MRNTMMDB";
// A unit quaternion as float arithmetic leaves it; further off is damage, not rounding.
constexpr double kUnitTolerance = 1e-3;
// style_tag(style) is one bit above the gaits' in a u32.
constexpr int kMaxStyles = 32 - kGaitCount;
// motion_database.fbs nests three deep (database, joint, name): the verifier refuses anything deeper than this.
constexpr flatbuffers::uoffset_t kMaxDepth = 8;

std::uint64_t fnv1a_64(std::string_view bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

template <class T>
T read_le(std::string_view bytes, std::size_t at) {
  T value = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i)
    value |= static_cast<T>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  return value;
}

template <class T>
void append_le(std::string& out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) out += static_cast<char>((value >> (8 * i)) & 0xff);
}

// What a file that is not a .mmdb looks like, for "found ...".
std::string describe_other_file(std::string_view bytes) {
  if (bytes.empty()) return "an empty file";
  if (bytes.starts_with(kMagic))
    return fmt::format("a header cut short at {} of {} bytes", bytes.size(), kMotionDatabaseHeaderSize);
  std::string_view text = bytes;
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // a UTF-8 byte order mark
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t' || text.front() == '\r' || text.front() == '\n'))
    text.remove_prefix(1);
  if (text.starts_with("HIERARCHY")) return "a BVH file";
  if (bytes.starts_with("glTF")) return "a glTF file (binary, .glb)";
  if (bytes.starts_with("Kaydara FBX Binary")) return "an FBX file";
  if (text.starts_with("{")) return "a JSON file (a .gltf, a project?)";
  return fmt::format("{} byte{} that {} not one", bytes.size(), bytes.size() == 1 ? "" : "s",
                     bytes.size() == 1 ? "is" : "are");
}

std::string quote_name(std::string_view name) {
  return name.size() > 40 ? fmt::format("\"{}...\"", name.substr(0, 36)) : fmt::format("\"{}\"", name);
}

// The first broken invariant of a database, as the parts of "PATH: expected X, found Y".
struct Problem {
  std::string path, expected, found;
};
using Check = std::optional<Problem>;

// "(x, y, z)" of an Eigen vector.
std::string describe(const auto& v) { return fmt::format("({})", fmt::join(v.data(), v.data() + v.size(), ", ")); }

// Element `index` of the per-frame array `array` (the path is formatted only for a problem: these run once
// per frame and joint).
Check check_finite(const char* array, std::size_t index, const auto& values) {
  if (values.allFinite()) return std::nullopt;
  return Problem{fmt::format("{}[{}]", array, index), "finite numbers", describe(values)};
}

Check check_unit(const char* array, std::size_t index, const Eigen::Quaternionf& q) {
  if (Check c = check_finite(array, index, q.coeffs())) return c;
  const double norm = q.coeffs().cast<double>().norm();
  if (std::abs(norm - 1) <= kUnitTolerance) return std::nullopt;
  return Problem{fmt::format("{}[{}]", array, index),
                 fmt::format("a unit quaternion (norm within {} of 1)", kUnitTolerance),
                 fmt::format("one of norm {}", norm)};
}

Check check_skeleton(const Skeleton& skeleton) {
  if (skeleton.joint_count() == 0) return Problem{"skeleton.joints", "at least one joint", "none"};
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joint(j);
    const std::string path = fmt::format("skeleton.joints[{}]", j);
    if (joint.name.empty()) return Problem{path + ".name", "a name", "an empty one"};
    if (!joint.offset.allFinite()) return Problem{path + ".offset", "finite numbers", describe(joint.offset)};
    if (!joint.rest_scale.allFinite())
      return Problem{path + ".rest_scale", "finite numbers", describe(joint.rest_scale)};
    const Eigen::Vector4d& q = joint.rest_rotation.coeffs();
    if (!q.allFinite()) return Problem{path + ".rest_rotation", "finite numbers", describe(q)};
    if (std::abs(q.norm() - 1) > kUnitTolerance)
      return Problem{path + ".rest_rotation", fmt::format("a unit quaternion (norm within {} of 1)", kUnitTolerance),
                     fmt::format("one of norm {}", q.norm())};
  }
  for (std::size_t s = 0; s < skeleton.end_sites().size(); ++s)
    if (const Eigen::Vector3d& offset = skeleton.end_sites()[s].offset; !offset.allFinite())
      return Problem{fmt::format("skeleton.end_sites[{}].offset", s), "finite numbers", describe(offset)};
  return std::nullopt;
}

Check check_ranges(const MotionDatabase& db) {
  const int frames = db.frame_count();
  if (db.ranges.empty()) return Problem{"ranges", "at least one range", "none"};
  int begin = 0;
  for (std::size_t i = 0; i < db.ranges.size(); ++i) {
    const MotionRange& range = db.ranges[i];
    const std::string path = fmt::format("ranges[{}]", i);
    if (range.begin != begin)
      return Problem{
          path + ".begin",
          i == 0 ? std::string("0, the first frame") : fmt::format("{}, where ranges[{}] ends", begin, i - 1),
          fmt::format("{}", range.begin)};
    if (range.end <= range.begin)
      return Problem{path + ".end", fmt::format("more than its begin, {}", range.begin), fmt::format("{}", range.end)};
    const bool last = i + 1 == db.ranges.size();
    if (range.end > frames || (last && range.end != frames))
      return Problem{path + ".end",
                     last ? fmt::format("{}, the frame count (the ranges cover every frame)", frames)
                          : fmt::format("at most {}, the frame count", frames),
                     fmt::format("{}", range.end)};
    if (static_cast<int>(range.gait) >= kGaitCount)
      return Problem{path + ".gait", fmt::format("a gait below {}", kGaitCount),
                     fmt::format("{}", static_cast<int>(range.gait))};
    if (range.style < 0 || range.style >= static_cast<int>(db.styles.size()))
      return Problem{path + ".style", fmt::format("a style index below {}", db.styles.size()),
                     fmt::format("{}", range.style)};
    const std::uint32_t tag = gait_bit(range.gait) | style_tag(range.style);
    for (int f = range.begin; f < range.end; ++f)
      if (db.tags[f] != tag)
        return Problem{fmt::format("tags[{}]", f),
                       fmt::format("{:#x} (gait {}, style {} of {})", tag, gait_name(range.gait), range.style, path),
                       fmt::format("{:#x}", db.tags[f])};
    begin = range.end;
  }
  return std::nullopt;
}

// Every invariant of MotionDatabase that the search and the controller rely on.
Check check_database(const MotionDatabase& db) {
  if (Check c = check_skeleton(db.skeleton)) return c;
  if (const std::string problem = validate_humanoid_map(db.skeleton, db.map); !problem.empty()) {
    // validate_humanoid_map says "ROLE: expected X, found Y".
    const std::size_t colon = problem.find(": expected ");
    const std::size_t comma = problem.find(", found ", colon);
    if (colon != std::string::npos && comma != std::string::npos)
      return Problem{"map." + problem.substr(0, colon), problem.substr(colon + 11, comma - colon - 11),
                     problem.substr(comma + 8)};
    return Problem{"map", "a valid humanoid map", problem};
  }
  if (!(std::isfinite(db.fps) && db.fps > 0 && db.fps <= 1000))
    return Problem{"fps", "a number above 0 and at most 1000", fmt::format("{}", db.fps)};
  if (!(std::isfinite(db.cm_per_unit) && db.cm_per_unit > 0))
    return Problem{"cm_per_unit", "a finite number above 0", fmt::format("{}", db.cm_per_unit)};
  if (!(std::isfinite(db.leg_length) && db.leg_length >= 0))
    return Problem{"leg_length", "a finite number at least 0", fmt::format("{}", db.leg_length)};
  if (db.styles.empty() || db.styles.size() > static_cast<std::size_t>(kMaxStyles))
    return Problem{"styles", fmt::format("1 to {} styles", kMaxStyles), fmt::format("{}", db.styles.size())};
  for (std::size_t s = 0; s < db.styles.size(); ++s) {
    if (db.styles[s].empty()) return Problem{fmt::format("styles[{}]", s), "a name", "an empty one"};
    if (std::find(db.styles.begin(), db.styles.begin() + static_cast<std::ptrdiff_t>(s), db.styles[s]) !=
        db.styles.begin() + static_cast<std::ptrdiff_t>(s))
      return Problem{fmt::format("styles[{}]", s), "a name no style before has", quote_name(db.styles[s])};
  }

  // The per-frame arrays: frame_count() frames (the root positions') of joint_count() joints.
  const std::size_t frames = db.root_positions.size(), joints = static_cast<std::size_t>(db.joint_count());
  if (frames > static_cast<std::size_t>(kMaxDatabaseFrames))
    return Problem{"root_positions", fmt::format("at most {} frames", kMaxDatabaseFrames), fmt::format("{}", frames)};
  const auto count = [&](const char* name, std::size_t size, std::size_t per_frame, const char* what) -> Check {
    if (size == frames * per_frame) return std::nullopt;
    const std::string expected =
        per_frame == 1        ? fmt::format("{} {} (one per frame)", frames, what)
        : per_frame == joints ? fmt::format("{} {} ({} frames x {} joints)", frames * per_frame, what, frames, joints)
                              : fmt::format("{} {} ({} frames x {})", frames * per_frame, what, frames, per_frame);
    return Problem{name, expected, fmt::format("{}", size)};
  };
  if (Check c = count("rotations", db.rotations.size(), joints, "rotations")) return c;
  if (Check c = count("translations", db.translations.size(), joints, "translations")) return c;
  if (Check c = count("root_facings", db.root_facings.size(), 1, "facings")) return c;
  if (Check c = count("contacts", db.contacts.size(), 1, "contacts")) return c;
  if (Check c = count("tags", db.tags.size(), 1, "tags")) return c;
  if (Check c = count("raw_features", db.raw_features.size(), kFeatureCount, "features")) return c;
  if (Check c = check_ranges(db)) return c;

  for (std::size_t i = 0; i < db.rotations.size(); ++i)
    if (Check c = check_unit("rotations", i, db.rotations[i])) return c;
  for (std::size_t i = 0; i < db.translations.size(); ++i)
    if (Check c = check_finite("translations", i, db.translations[i])) return c;
  for (std::size_t f = 0; f < frames; ++f) {
    if (Check c = check_finite("root_positions", f, db.root_positions[f])) return c;
    const Eigen::Quaternionf& facing = db.root_facings[f];
    if (Check c = check_unit("root_facings", f, facing)) return c;
    if (std::abs(facing.x()) > kUnitTolerance || std::abs(facing.z()) > kUnitTolerance)
      return Problem{fmt::format("root_facings[{}]", f),
                     fmt::format("a rotation about +Y (x and z within {} of 0)", kUnitTolerance),
                     fmt::format("x {}, z {}", facing.x(), facing.z())};
    if (db.contacts[f] > 3)
      return Problem{fmt::format("contacts[{}]", f), "bits 0 and 1 only (the left and right foot)",
                     fmt::format("{:#x}", db.contacts[f])};
  }
  for (std::size_t i = 0; i < db.raw_features.size(); ++i)
    if (!std::isfinite(db.raw_features[i]))
      return Problem{fmt::format("raw_features[{}]", i), "a finite number", fmt::format("{}", db.raw_features[i])};
  for (int i = 0; i < kFeatureCount; ++i) {
    if (!std::isfinite(db.feature_mean[i]))
      return Problem{fmt::format("feature_mean[{}]", i), "a finite number", fmt::format("{}", db.feature_mean[i])};
    if (!(std::isfinite(db.feature_deviation[i]) && db.feature_deviation[i] > 0))
      return Problem{fmt::format("feature_deviation[{}]", i), "a finite number above 0",
                     fmt::format("{}", db.feature_deviation[i])};
  }
  return std::nullopt;
}

// The payload's tables as a MotionDatabase, checked only as far as building it needs; check_database then
// checks the rest. Every table, string and vector read is charged against the payload's size: a writer that
// shares storage between fields (one joint table behind a million offsets) could otherwise make this allocate
// far more than the file holds.
class PayloadReader {
 public:
  PayloadReader(std::string_view file, std::size_t payload_size) : file_(file), budget_(payload_size) {}

  [[noreturn]] void fail(std::string_view path, std::string_view expected, std::string_view found) const {
    throw InputError(fmt::format("{}: {}: expected {}, found {}", file_, path, expected, found));
  }

  MotionDatabase read(const mmdb::Database& in) {
    MotionDatabase db;
    read_skeleton(in, db.skeleton);
    read_map(in, db);
    db.fps = in.fps();
    db.cm_per_unit = in.cm_per_unit();
    db.leg_length = in.leg_length();
    if (const auto* styles = in.styles()) {
      charge("styles", 4 * styles->size());
      for (flatbuffers::uoffset_t s = 0; s < styles->size(); ++s)
        db.styles.push_back(read_string(styles->Get(s), fmt::format("styles[{}]", s)));
    }
    if (const auto* ranges = in.ranges()) {
      // No range is empty: at most one per frame (a range takes fewer bytes in the payload than in memory).
      const std::size_t frames = in.root_positions() == nullptr ? 0 : in.root_positions()->size() / 3;
      if (ranges->size() > frames)
        fail("ranges", fmt::format("at most one range per frame ({})", frames), fmt::format("{}", ranges->size()));
      charge("ranges", 4 * ranges->size());
      for (flatbuffers::uoffset_t i = 0; i < ranges->size(); ++i) {
        const mmdb::Range* r = ranges->Get(i);
        const std::string path = fmt::format("ranges[{}]", i);
        charge(path, 4);  // the table's offset to its vtable, at least
        MotionRange range;
        range.name = read_string(r->name(), path + ".name");
        range.begin = r->begin();
        range.end = r->end();
        range.gait = static_cast<Gait>(r->gait());
        range.style = r->style();
        range.mirrored = r->mirrored();
        db.ranges.push_back(std::move(range));
      }
    }
    read_quaternions(in.rotations(), "rotations", db.rotations);
    read_vectors(in.translations(), "translations", db.translations);
    read_vectors(in.root_positions(), "root_positions", db.root_positions);
    read_quaternions(in.root_facings(), "root_facings", db.root_facings);
    read_scalars(in.contacts(), "contacts", db.contacts);
    read_scalars(in.tags(), "tags", db.tags);
    read_scalars(in.raw_features(), "raw_features", db.raw_features);
    read_features(in.feature_mean(), "feature_mean", db.feature_mean);
    read_features(in.feature_deviation(), "feature_deviation", db.feature_deviation);
    return db;
  }

 private:
  void charge(std::string_view path, std::size_t bytes) {
    if (bytes > budget_) fail(path, "fields that share no storage", "more bytes of fields than the payload holds");
    budget_ -= bytes;
  }

  std::string read_string(const flatbuffers::String* s, const std::string& path) {
    if (s == nullptr) return {};
    charge(path, 4 + s->size());
    return s->str();
  }

  static Eigen::Vector3d vec3(const mmdb::Vec3& v) { return {v.x(), v.y(), v.z()}; }

  template <class T>
  const T& required(const T* value, const std::string& path, const char* what) const {
    if (value == nullptr) fail(path, what, "none");
    return *value;
  }

  void read_skeleton(const mmdb::Database& in, Skeleton& skeleton) {
    if (const auto* joints = in.joints()) {
      charge("skeleton.joints", 4 * joints->size());
      for (flatbuffers::uoffset_t j = 0; j < joints->size(); ++j) {
        const mmdb::Joint* in_joint = joints->Get(j);
        const std::string path = fmt::format("skeleton.joints[{}]", j);
        // The three structs and the offset to the vtable: the least a joint takes in the payload.
        charge(path, 4 + 2 * sizeof(mmdb::Vec3) + sizeof(mmdb::Quat));
        Joint joint;
        joint.name = read_string(in_joint->name(), path + ".name");
        if (joint.name.empty()) fail(path + ".name", "a name", "an empty one");
        const std::string name = joint.name;
        joint.parent = in_joint->parent();
        joint.offset = vec3(required(in_joint->offset(), path + ".offset", "an offset"));
        const mmdb::Quat& q = required(in_joint->rest_rotation(), path + ".rest_rotation", "a rotation");
        joint.rest_rotation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
        joint.rest_scale = vec3(required(in_joint->rest_scale(), path + ".rest_scale", "a scale"));
        if (joint.parent < -1 || joint.parent >= static_cast<int>(j))
          fail(path + ".parent", fmt::format("-1 or a joint before {} (parents come first)", j),
               fmt::format("{}", joint.parent));
        try {
          skeleton.add_joint(std::move(joint));
        } catch (const std::invalid_argument&) {  // the parent is checked above: the name is used twice
          fail(path + ".name", "a name no joint before has", quote_name(name));
        }
      }
    }
    if (const auto* sites = in.end_sites()) {
      charge("skeleton.end_sites", 4 * sites->size());
      for (flatbuffers::uoffset_t s = 0; s < sites->size(); ++s) {
        const mmdb::EndSite* site = sites->Get(s);
        const std::string path = fmt::format("skeleton.end_sites[{}]", s);
        charge(path, 4 + sizeof(mmdb::Vec3));
        if (site->parent() < 0 || site->parent() >= skeleton.joint_count())
          fail(path + ".parent", fmt::format("a joint below {}", skeleton.joint_count()),
               fmt::format("{}", site->parent()));
        skeleton.add_end_site({site->parent(), vec3(required(site->offset(), path + ".offset", "an offset"))});
      }
    }
  }

  void read_map(const mmdb::Database& in, MotionDatabase& db) {
    const auto* roles = in.roles();
    const std::size_t count = roles == nullptr ? 0 : roles->size();
    if (count != kHumanoidRoleCount)
      fail("map.roles", fmt::format("{} roles (one per humanoid role, some empty)", kHumanoidRoleCount),
           fmt::format("{}", count));
    for (int r = 0; r < kHumanoidRoleCount; ++r) {
      const auto* joints = roles->Get(static_cast<flatbuffers::uoffset_t>(r))->joints();
      if (joints == nullptr) continue;
      charge(fmt::format("map.{}", humanoid_role_name(static_cast<HumanoidRole>(r))), 4 + 4 * joints->size());
      db.map.roles[r].assign(joints->begin(), joints->end());
    }
  }

  template <class T>
  void read_scalars(const flatbuffers::Vector<T>* in, const char* name, std::vector<T>& out) {
    if (in == nullptr) return;
    charge(name, 4 + sizeof(T) * in->size());
    out.assign(in->begin(), in->end());
  }

  void read_quaternions(const flatbuffers::Vector<float>* in, const char* name, std::vector<Eigen::Quaternionf>& out) {
    if (in == nullptr) return;
    charge(name, 4 + 4 * in->size());
    if (in->size() % 4 != 0)
      fail(name, "x, y, z, w per quaternion (a multiple of 4 numbers)", fmt::format("{}", in->size()));
    out.resize(in->size() / 4);
    for (std::size_t i = 0; i < out.size(); ++i) {
      const auto at = static_cast<flatbuffers::uoffset_t>(4 * i);
      out[i] = Eigen::Quaternionf(in->Get(at + 3), in->Get(at), in->Get(at + 1), in->Get(at + 2));
    }
  }

  void read_vectors(const flatbuffers::Vector<float>* in, const char* name, std::vector<Eigen::Vector3f>& out) {
    if (in == nullptr) return;
    charge(name, 4 + 4 * in->size());
    if (in->size() % 3 != 0) fail(name, "x, y, z per vector (a multiple of 3 numbers)", fmt::format("{}", in->size()));
    out.resize(in->size() / 3);
    for (std::size_t i = 0; i < out.size(); ++i) {
      const auto at = static_cast<flatbuffers::uoffset_t>(3 * i);
      out[i] = Eigen::Vector3f(in->Get(at), in->Get(at + 1), in->Get(at + 2));
    }
  }

  void read_features(const flatbuffers::Vector<float>* in, const char* name, std::array<float, kFeatureCount>& out) {
    const std::size_t size = in == nullptr ? 0 : in->size();
    if (size != kFeatureCount)
      fail(name, fmt::format("{} numbers, one per feature", kFeatureCount), fmt::format("{}", size));
    std::copy(in->begin(), in->end(), out.begin());
  }

  std::string file_;
  std::size_t budget_;
};

std::string format_problem(const Problem& p) {
  return fmt::format("{}: expected {}, found {}", p.path, p.expected, p.found);
}

flatbuffers::Offset<flatbuffers::Vector<float>> float_vector(flatbuffers::FlatBufferBuilder& fbb, std::size_t count,
                                                             const auto& write) {
  float* out = nullptr;
  const auto offset = fbb.CreateUninitializedVector(count, &out);
  write(out);
  return offset;
}

}  // namespace

std::string motion_database_file(std::string_view payload) {
  std::string out;
  out.reserve(kMotionDatabaseHeaderSize + payload.size());
  out += kMagic;
  append_le<std::uint32_t>(out, kMotionDatabaseVersion);
  append_le<std::uint32_t>(out, 0);
  append_le<std::uint64_t>(out, payload.size());
  append_le<std::uint64_t>(out, fnv1a_64(payload));
  out += payload;
  return out;
}

std::string format_motion_database(const MotionDatabase& db) {
  if (const Check problem = check_database(db))
    throw std::invalid_argument("format_motion_database: " + format_problem(*problem));
  const std::size_t frames = db.root_positions.size(), poses = db.rotations.size();
  // An upper bound of the payload: the arrays, and each table and string with room for its vtable and padding.
  std::size_t bound = 4096 + poses * 28 + frames * (12 + 16 + 1 + 4 + 4 * kFeatureCount);
  for (const Joint& joint : db.skeleton.joints()) bound += 128 + joint.name.size();
  bound += 64 * db.skeleton.end_sites().size();
  for (const auto& role : db.map.roles) bound += 16 + 4 * role.size();
  for (const std::string& style : db.styles) bound += 16 + style.size();
  for (const MotionRange& range : db.ranges) bound += 64 + range.name.size();
  if (bound > kMaxMotionDatabasePayload)
    throw std::invalid_argument(
        fmt::format("format_motion_database: a payload of up to {} bytes, above the {} bytes of the format", bound,
                    kMaxMotionDatabasePayload));

  flatbuffers::FlatBufferBuilder fbb(std::min<std::size_t>(bound, std::size_t{1} << 20));
  std::vector<flatbuffers::Offset<mmdb::Joint>> joints;
  for (const Joint& joint : db.skeleton.joints()) {
    const mmdb::Vec3 offset(joint.offset.x(), joint.offset.y(), joint.offset.z());
    const Eigen::Quaterniond& r = joint.rest_rotation;
    const mmdb::Quat rotation(r.x(), r.y(), r.z(), r.w());
    const mmdb::Vec3 scale(joint.rest_scale.x(), joint.rest_scale.y(), joint.rest_scale.z());
    joints.push_back(mmdb::CreateJoint(fbb, fbb.CreateString(joint.name), joint.parent, &offset, &rotation, &scale));
  }
  std::vector<flatbuffers::Offset<mmdb::EndSite>> sites;
  for (const EndSite& site : db.skeleton.end_sites()) {
    const mmdb::Vec3 offset(site.offset.x(), site.offset.y(), site.offset.z());
    sites.push_back(mmdb::CreateEndSite(fbb, site.parent, &offset));
  }
  std::vector<flatbuffers::Offset<mmdb::Role>> roles;
  for (const auto& role : db.map.roles) roles.push_back(mmdb::CreateRole(fbb, fbb.CreateVector(role)));
  std::vector<flatbuffers::Offset<mmdb::Range>> ranges;
  for (const MotionRange& range : db.ranges)
    ranges.push_back(mmdb::CreateRange(fbb, fbb.CreateString(range.name), range.begin, range.end,
                                       static_cast<std::uint8_t>(range.gait), range.style, range.mirrored));
  const auto quaternions = [&](const std::vector<Eigen::Quaternionf>& qs) {
    return float_vector(fbb, 4 * qs.size(), [&](float* out) {
      for (const Eigen::Quaternionf& q : qs) out = std::copy_n(q.coeffs().data(), 4, out);  // x, y, z, w
    });
  };
  const auto vectors = [&](const std::vector<Eigen::Vector3f>& vs) {
    return float_vector(fbb, 3 * vs.size(), [&](float* out) {
      for (const Eigen::Vector3f& v : vs) out = std::copy_n(v.data(), 3, out);
    });
  };
  const auto styles = fbb.CreateVectorOfStrings(db.styles);
  const auto rotations = quaternions(db.rotations);
  const auto translations = vectors(db.translations);
  const auto root_positions = vectors(db.root_positions);
  const auto root_facings = quaternions(db.root_facings);
  const auto contacts = fbb.CreateVector(db.contacts);
  const auto tags = fbb.CreateVector(db.tags);
  const auto raw_features = fbb.CreateVector(db.raw_features);
  const auto mean = fbb.CreateVector(db.feature_mean.data(), db.feature_mean.size());
  const auto deviation = fbb.CreateVector(db.feature_deviation.data(), db.feature_deviation.size());
  fbb.Finish(mmdb::CreateDatabase(fbb, fbb.CreateVector(joints), fbb.CreateVector(sites), fbb.CreateVector(roles),
                                  db.fps, db.cm_per_unit, db.leg_length, styles, fbb.CreateVector(ranges), rotations,
                                  translations, root_positions, root_facings, contacts, tags, raw_features, mean,
                                  deviation));
  return motion_database_file(std::string_view(reinterpret_cast<const char*>(fbb.GetBufferPointer()), fbb.GetSize()));
}

MotionDatabase parse_motion_database(std::string_view bytes, std::string_view file) {
  if (bytes.size() < kMotionDatabaseHeaderSize || !bytes.starts_with(kMagic))
    throw InputError(
        fmt::format("{}: expected a Marionette motion database (.mmdb), found {}", file, describe_other_file(bytes)));
  if (const auto version = read_le<std::uint32_t>(bytes, 8); version != kMotionDatabaseVersion)
    throw InputError(fmt::format(
        "{}: expected motion database version {}, found version {} (rebuild it with `marionette match build`)", file,
        kMotionDatabaseVersion, version));
  if (const auto flags = read_le<std::uint32_t>(bytes, 12); flags != 0)
    throw InputError(fmt::format("{}: expected motion database flags 0, found {:#x}", file, flags));
  const auto size = read_le<std::uint64_t>(bytes, 16);
  const auto checksum = read_le<std::uint64_t>(bytes, 24);
  const std::string_view payload = bytes.substr(kMotionDatabaseHeaderSize);
  if (const std::uint64_t found = fnv1a_64(payload); size != payload.size() || checksum != found)
    throw InputError(fmt::format(
        "{}: expected {} bytes of payload with checksum {:016x}, found {} bytes with checksum {:016x} (the file is "
        "damaged or truncated)",
        file, size, checksum, payload.size(), found));
  if (payload.size() > kMaxMotionDatabasePayload)
    throw InputError(fmt::format("{}: expected a payload of at most {} bytes, found {}", file,
                                 kMaxMotionDatabasePayload, payload.size()));

  // FlatBuffers reads scalars in place: the payload must be aligned as its largest (8 bytes). A file read
  // into a string is; a view into other memory may not be.
  std::vector<std::uint64_t> aligned;
  const auto* data = reinterpret_cast<const std::uint8_t*>(payload.data());
  if (reinterpret_cast<std::uintptr_t>(data) % alignof(std::uint64_t) != 0) {
    aligned.resize((payload.size() + 7) / 8);
    std::memcpy(aligned.data(), payload.data(), payload.size());
    data = reinterpret_cast<const std::uint8_t*>(aligned.data());
  }
  // The verifier reaches each table through a 4-byte offset: at most one visit per 4 bytes.
  const auto max_tables = static_cast<flatbuffers::uoffset_t>(payload.size() / 4 + 1);
  flatbuffers::Verifier verifier(data, payload.size(), kMaxDepth, max_tables);
  if (!mmdb::VerifyDatabaseBuffer(verifier))
    throw InputError(
        fmt::format("{}: expected a FlatBuffers payload of motion_database.fbs, found {} bytes that do not verify",
                    file, payload.size()));

  PayloadReader reader(file, payload.size());
  MotionDatabase db = reader.read(*mmdb::GetDatabase(data));
  if (const Check problem = check_database(db)) reader.fail(problem->path, problem->expected, problem->found);
  return db;
}

MotionDatabase read_motion_database(const std::filesystem::path& path) {
  return parse_motion_database(read_file(path, kMotionDatabaseHeaderSize + kMaxMotionDatabasePayload), path.string());
}

void write_motion_database(const std::filesystem::path& path, const MotionDatabase& db) {
  write_file_atomically(path, format_motion_database(db));
}

}  // namespace marionette
