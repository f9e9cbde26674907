#include "marionette/assimp/assimp_scene_wire.hpp"

#include <cstdint>
#include <cstring>
#include <span>
#include <new>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>

#include "marionette/io/input_error.hpp"

namespace marionette {
namespace {

// The scalars a value is made of: numbers and enums are one, Eigen types and index triples fixed arrays of
// one scalar type. Values go through the wire as their scalars' bytes.
template <class T>
auto scalars(T& value) {
  if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>)
    return std::span<T, 1>(&value, 1);
  else if constexpr (requires { value.coeffs(); })  // quaternions: x y z w
    return std::span(value.coeffs().data(), 4);
  else  // fixed-size Eigen vectors and transforms, std::array: their scalars and nothing else
    return std::span(value.data(), sizeof(T) / sizeof(*value.data()));
}

class ByteWriter {
 public:
  template <class T>
  void pod(const T& value) {
    const auto s = scalars(value);
    out_.append(reinterpret_cast<const char*>(s.data()), s.size_bytes());
  }
  void count(std::size_t n) { pod(static_cast<std::uint64_t>(n)); }
  void string(std::string_view s) {
    count(s.size());
    out_.append(s);
  }
  template <class T>
  void array(const std::vector<T>& values) {
    count(values.size());
    for (const T& v : values) pod(v);
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

struct Malformed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}

  template <class T>
  T pod() {
    T value{};
    const auto s = scalars(value);
    std::memcpy(s.data(), take(s.size_bytes(), "a number"), s.size_bytes());
    return value;
  }
  // A count of items of at least `item_bytes` each, which the bytes left must be able to hold.
  std::size_t count(std::size_t item_bytes) {
    const auto n = pod<std::uint64_t>();
    if (item_bytes > 0 && n > (bytes_.size() - at_) / item_bytes)
      throw Malformed(fmt::format("a count of {} at byte {}, more than the bytes left hold", n, at_ - 8));
    return static_cast<std::size_t>(n);
  }
  std::string string() {
    const std::size_t n = count(1);
    return std::string(take(n, "a string"), n);
  }
  template <class T>
  std::vector<T> array() {
    T probe{};
    std::vector<T> values(count(scalars(probe).size_bytes()));
    for (T& v : values) v = pod<T>();
    return values;
  }
  bool at_end() const { return at_ == bytes_.size(); }

 private:
  const char* take(std::size_t n, std::string_view what) {
    if (n > bytes_.size() - at_) throw Malformed(fmt::format("the end of the bytes in {} at byte {}", what, at_));
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }

  std::string_view bytes_;
  std::size_t at_ = 0;
};

// Magic and version: bytes from some other producer fail at once.
constexpr std::uint32_t kMagic = 0x4D415353;  // "MASS"

template <class V>
void write_track(ByteWriter& w, const RawTrack<V>& track) {
  w.pod(static_cast<std::uint8_t>(track.interpolation));
  w.array(track.times);
  w.array(track.values);
}

template <class V>
RawTrack<V> read_track(ByteReader& r) {
  RawTrack<V> track;
  const auto interpolation = r.pod<std::uint8_t>();
  if (interpolation > static_cast<std::uint8_t>(TrackInterpolation::CubicSpline))
    throw Malformed(fmt::format("interpolation {}", interpolation));
  track.interpolation = static_cast<TrackInterpolation>(interpolation);
  track.times = r.array<double>();
  track.values = r.array<V>();
  return track;
}

}  // namespace

std::string encode_assimp_scene(const AssimpScene& scene) {
  ByteWriter w;
  w.pod(kMagic);
  const Skeleton& skeleton = scene.skeleton;
  w.count(skeleton.joints().size());
  for (const Joint& joint : skeleton.joints()) {
    w.string(joint.name);
    w.pod(static_cast<std::int32_t>(joint.parent));
    w.pod(joint.offset);
    w.pod(joint.rest_rotation);
    w.pod(joint.rest_scale);
  }
  w.count(skeleton.end_sites().size());
  for (const EndSite& site : skeleton.end_sites()) {
    w.pod(static_cast<std::int32_t>(site.parent));
    w.pod(site.offset);
  }
  w.count(scene.meshes.size());
  for (const SkinnedMesh& mesh : scene.meshes) {
    w.string(mesh.name);
    w.array(mesh.positions);
    w.array(mesh.normals);
    w.array(mesh.uvs);
    w.array(mesh.triangles);
    w.pod(static_cast<std::int32_t>(mesh.influences_per_vertex));
    w.array(mesh.joints);
    w.array(mesh.weights);
    w.array(mesh.inverse_bind);
  }
  w.count(scene.clips.size());
  for (const RawTrackClip& clip : scene.clips) {
    w.string(clip.name);
    w.pod(clip.duration);
    w.count(clip.joints.size());
    for (const RawJointTracks& tracks : clip.joints) {
      write_track(w, tracks.translation);
      write_track(w, tracks.rotation);
      write_track(w, tracks.scale);
    }
  }
  w.pod(static_cast<std::uint8_t>(scene.unit_scale_factor.has_value()));
  w.pod(scene.unit_scale_factor.value_or(0.0));
  w.count(scene.warnings.size());
  for (const std::string& warning : scene.warnings) w.string(warning);
  return w.take();
}

AssimpScene decode_assimp_scene(std::string_view bytes, std::string_view file) {
  // Each item's smallest encoding, for the counts' bound: a joint is more than its name's length.
  constexpr std::size_t kCountBytes = 8;
  AssimpScene scene;
  try {
    ByteReader r(bytes);
    if (r.pod<std::uint32_t>() != kMagic) throw Malformed("no scene header");
    for (std::size_t j = 0, n = r.count(kCountBytes); j < n; ++j) {
      Joint joint;
      joint.name = r.string();
      joint.parent = r.pod<std::int32_t>();
      joint.offset = r.pod<Eigen::Vector3d>();
      joint.rest_rotation = r.pod<Eigen::Quaterniond>();
      joint.rest_scale = r.pod<Eigen::Vector3d>();
      scene.skeleton.add_joint(std::move(joint));
    }
    for (std::size_t s = 0, n = r.count(4 + sizeof(Eigen::Vector3d)); s < n; ++s) {
      EndSite site;
      site.parent = r.pod<std::int32_t>();
      site.offset = r.pod<Eigen::Vector3d>();
      scene.skeleton.add_end_site(site);
    }
    const auto joint_count = static_cast<std::size_t>(scene.skeleton.joint_count());
    for (std::size_t m = 0, n = r.count(kCountBytes); m < n; ++m) {
      SkinnedMesh mesh;
      mesh.name = r.string();
      mesh.positions = r.array<Eigen::Vector3f>();
      mesh.normals = r.array<Eigen::Vector3f>();
      mesh.uvs = r.array<Eigen::Vector2f>();
      mesh.triangles = r.array<std::array<std::uint32_t, 3>>();
      mesh.influences_per_vertex = r.pod<std::int32_t>();
      mesh.joints = r.array<std::uint16_t>();
      mesh.weights = r.array<float>();
      mesh.inverse_bind = r.array<Transform>();
      const auto stride = static_cast<std::size_t>(std::max(mesh.influences_per_vertex, 0));
      if (stride < 1 || stride > kMaxInfluences || mesh.joints.size() != mesh.vertex_count() * stride ||
          mesh.weights.size() != mesh.joints.size() || mesh.inverse_bind.size() != joint_count)
        throw Malformed(fmt::format("mesh {} with influences or bind matrices that do not fit together", m));
      std::vector<std::string> ignored;  // the child already warned about what it repaired
      if (const MeshProblem problem = validate_skinned_mesh(mesh, ignored)) throw Malformed(*problem);
      scene.meshes.push_back(std::move(mesh));
    }
    for (std::size_t c = 0, n = r.count(kCountBytes); c < n; ++c) {
      RawTrackClip clip;
      clip.name = r.string();
      clip.duration = r.pod<double>();
      clip.joints.resize(r.count(3 * (1 + 2 * kCountBytes)));
      for (RawJointTracks& tracks : clip.joints) {
        tracks.translation = read_track<Eigen::Vector3d>(r);
        tracks.rotation = read_track<Eigen::Quaterniond>(r);
        tracks.scale = read_track<Eigen::Vector3d>(r);
      }
      if (const std::string problem = validate_track_clip(clip, static_cast<int>(joint_count)); !problem.empty())
        throw Malformed(fmt::format("clip {}: {}", c, problem));
      scene.clips.push_back(std::move(clip));
    }
    const bool has_unit = r.pod<std::uint8_t>() != 0;
    const auto unit = r.pod<double>();
    if (has_unit) scene.unit_scale_factor = unit;
    for (std::size_t k = 0, n = r.count(kCountBytes); k < n; ++k) scene.warnings.push_back(r.string());
    if (!r.at_end()) throw Malformed("bytes after the scene");
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {  // Malformed, and Skeleton's checks
    throw InputError(
        fmt::format("{}: expected a scene from the assimp import, found bytes that are not one ({})", file, e.what()));
  }
  return scene;
}

}  // namespace marionette
