#include "marionette/gltf/gltf_writer.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>
#include <set>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "marionette/io/file.hpp"
#include "marionette/skeleton/pose.hpp"

namespace marionette {
namespace {

using Json = nlohmann::ordered_json;

constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kFloat = 5126;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

template <class T>
constexpr int component_type_of() {
  if constexpr (std::is_same_v<T, float>) return kFloat;
  if constexpr (std::is_same_v<T, std::uint16_t>) return kUnsignedShort;
  if constexpr (std::is_same_v<T, std::uint32_t>) return kUnsignedInt;
}

// The JSON document and the binary chunk it describes, built together.
struct Document {
  Json json = Json::object();
  std::string bin;

  Json& array(const char* name) {
    if (!json.contains(name)) json[name] = Json::array();
    return json[name];
  }
  static int last(const Json& array) { return static_cast<int>(array.size()) - 1; }

  int add_view(const void* data, std::size_t size, std::optional<int> target) {
    bin.append((4 - bin.size() % 4) % 4, '\0');
    Json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
    if (target) view["target"] = *target;
    bin.append(static_cast<const char*>(data), size);
    array("bufferViews").push_back(std::move(view));
    return last(json["bufferViews"]);
  }

  // An accessor over `values`, `components` of them per element of glTF type `type`. POSITION and
  // animation inputs must carry their bounds (glTF 2.0, 3.6.2.4 and 3.11).
  template <class T>
  int add_accessor(const std::vector<T>& values, int components, const char* type, std::optional<int> target,
                   bool bounds = false) {
    const std::size_t count = values.size() / static_cast<std::size_t>(components);
    Json a = {{"bufferView", add_view(values.data(), values.size() * sizeof(T), target)},
              {"componentType", component_type_of<T>()},
              {"count", count},
              {"type", type}};
    if (bounds) {
      std::vector<T> lo(values.begin(), values.begin() + components), hi = lo;
      for (std::size_t i = 0; i < values.size(); ++i) {
        const std::size_t c = i % static_cast<std::size_t>(components);
        lo[c] = std::min(lo[c], values[i]);
        hi[c] = std::max(hi[c], values[i]);
      }
      a["min"] = lo;
      a["max"] = hi;
    }
    array("accessors").push_back(std::move(a));
    return last(json["accessors"]);
  }
};

// ---- Nodes ----

Json joint_node(const Joint& joint, const std::vector<int>& children) {
  Json node = {{"name", joint.name}};
  if (!joint.offset.isZero()) node["translation"] = {joint.offset.x(), joint.offset.y(), joint.offset.z()};
  const Eigen::Quaterniond& q = joint.rest_rotation;
  if (!q.coeffs().isApprox(Eigen::Quaterniond::Identity().coeffs(), 0.0))
    node["rotation"] = {q.x(), q.y(), q.z(), q.w()};
  if (joint.rest_scale != Eigen::Vector3d::Ones())
    node["scale"] = {joint.rest_scale.x(), joint.rest_scale.y(), joint.rest_scale.z()};
  if (!children.empty()) node["children"] = children;
  return node;
}

void add_joint_nodes(Document& d, const Skeleton& skeleton) {
  std::vector<std::vector<int>> children(skeleton.joint_count());
  for (int j = 0; j < skeleton.joint_count(); ++j)
    if (skeleton.joint(j).parent >= 0) children[skeleton.joint(j).parent].push_back(j);
  for (int j = 0; j < skeleton.joint_count(); ++j)
    d.array("nodes").push_back(joint_node(skeleton.joint(j), children[j]));
}

// ---- Skins ----

// Meshes that share inverse bind matrices, and the joints their skin lists.
struct SkinGroup {
  const std::vector<Transform>* inverse_bind;
  std::vector<int> joints;                    // skeleton joints, increasing
  std::vector<std::uint16_t> index_of_joint;  // skeleton joint -> position in `joints`
};

bool same_binds(const std::vector<Transform>& a, const std::vector<Transform>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const Transform& x, const Transform& y) {
           return x.matrix() == y.matrix();
         });
}

// Each mesh's group; `groups` gets one per distinct set of inverse bind matrices.
std::vector<int> group_meshes(std::span<const SkinnedMesh> meshes, std::vector<SkinGroup>& groups) {
  std::vector<int> group_of(meshes.size());
  std::vector<std::set<int>> joints;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const SkinnedMesh& mesh = meshes[m];
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const SkinGroup& g) { return same_binds(*g.inverse_bind, mesh.inverse_bind); });
    if (it == groups.end()) {
      groups.push_back({&mesh.inverse_bind, {}, {}});
      joints.emplace_back();
      it = groups.end() - 1;
      for (std::size_t j = 0; j < mesh.inverse_bind.size(); ++j)
        if (!mesh.inverse_bind[j].matrix().isIdentity(0.0)) joints.back().insert(static_cast<int>(j));
    }
    const auto g = static_cast<std::size_t>(it - groups.begin());
    group_of[m] = static_cast<int>(g);
    for (std::size_t i = 0; i < mesh.weights.size(); ++i)
      if (mesh.weights[i] > 0.0f) joints[g].insert(mesh.joints[i]);
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    groups[g].joints.assign(joints[g].begin(), joints[g].end());
    groups[g].index_of_joint.assign(groups[g].inverse_bind->size(), 0);
    for (std::size_t k = 0; k < groups[g].joints.size(); ++k)
      groups[g].index_of_joint[groups[g].joints[k]] = static_cast<std::uint16_t>(k);
  }
  return group_of;
}

void add_skin(Document& d, const SkinGroup& group) {
  std::vector<float> matrices;
  for (int j : group.joints) {
    const Eigen::Matrix<double, 3, 4>& m = (*group.inverse_bind)[j].matrix();
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 3; ++r) matrices.push_back(static_cast<float>(m(r, c)));
      matrices.push_back(c == 3 ? 1.0f : 0.0f);
    }
  }
  const int accessor = d.add_accessor(matrices, 16, "MAT4", std::nullopt);
  d.array("skins").push_back({{"joints", group.joints}, {"inverseBindMatrices", accessor}});
}

// ---- Meshes ----

// JOINTS_s and WEIGHTS_s: influences 4s to 4s + 3 of every vertex, joints as positions in the skin.
void add_influence_set(Document& d, Json& attributes, const SkinnedMesh& mesh, const SkinGroup& group, int set) {
  std::vector<std::uint16_t> joints;
  std::vector<float> weights;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const auto vj = mesh.vertex_joints(v);
    const auto vw = mesh.vertex_weights(v);
    for (int k = 4 * set; k < 4 * set + 4; ++k) {
      const bool used = k < mesh.influences_per_vertex && vw[k] > 0.0f;
      joints.push_back(used ? group.index_of_joint[vj[k]] : 0);
      weights.push_back(used ? vw[k] : 0.0f);
    }
  }
  attributes[fmt::format("JOINTS_{}", set)] = d.add_accessor(joints, 4, "VEC4", kArrayBuffer);
  attributes[fmt::format("WEIGHTS_{}", set)] = d.add_accessor(weights, 4, "VEC4", kArrayBuffer);
}

template <class Vector>
std::vector<float> flatten(const std::vector<Vector>& vectors) {
  std::vector<float> out;
  out.reserve(vectors.size() * Vector::RowsAtCompileTime);
  for (const Vector& v : vectors) out.insert(out.end(), v.data(), v.data() + Vector::RowsAtCompileTime);
  return out;
}

Json mesh_json(Document& d, const SkinnedMesh& mesh, const SkinGroup& group) {
  Json attributes = Json::object();
  attributes["POSITION"] = d.add_accessor(flatten(mesh.positions), 3, "VEC3", kArrayBuffer, true);
  if (!mesh.normals.empty()) attributes["NORMAL"] = d.add_accessor(flatten(mesh.normals), 3, "VEC3", kArrayBuffer);
  if (!mesh.uvs.empty()) attributes["TEXCOORD_0"] = d.add_accessor(flatten(mesh.uvs), 2, "VEC2", kArrayBuffer);
  for (int set = 0; 4 * set < mesh.influences_per_vertex; ++set) add_influence_set(d, attributes, mesh, group, set);
  std::vector<std::uint32_t> indices;
  indices.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) indices.insert(indices.end(), t.begin(), t.end());
  Json primitive = {{"attributes", std::move(attributes)}, {"mode", 4}};
  if (!indices.empty()) primitive["indices"] = d.add_accessor(indices, 1, "SCALAR", kElementArrayBuffer);
  return {{"name", mesh.name}, {"primitives", Json::array({std::move(primitive)})}};
}

// ---- Animations ----

const char* interpolation_name(TrackInterpolation i) {
  switch (i) {
    case TrackInterpolation::Step: return "STEP";
    case TrackInterpolation::CubicSpline: return "CUBICSPLINE";
    case TrackInterpolation::Linear: break;
  }
  return "LINEAR";
}

// One animation's samplers and channels; tracks with the same key times share their input accessor.
class AnimationBuilder {
 public:
  explicit AnimationBuilder(Document& d) : d_(d) {}

  void add(int node, const char* path, TrackInterpolation interpolation, const std::vector<double>& times,
           const std::vector<float>& values, int components) {
    const int input = input_for(times);
    samplers_.push_back(
        {{"input", input},
         {"interpolation", interpolation_name(interpolation)},
         {"output", d_.add_accessor(values, components, components == 4 ? "VEC4" : "VEC3", std::nullopt)}});
    channels_.push_back({{"sampler", Document::last(samplers_)}, {"target", {{"node", node}, {"path", path}}}});
  }

  // Appends the animation, unless it has no channel.
  void finish(const std::string& name) {
    if (channels_.empty()) return;
    d_.array("animations")
        .push_back({{"name", name}, {"samplers", std::move(samplers_)}, {"channels", std::move(channels_)}});
  }

 private:
  int input_for(const std::vector<double>& times) {
    for (const auto& [known, accessor] : inputs_)
      if (known == times) return accessor;
    const std::vector<float> t(times.begin(), times.end());
    const int accessor = d_.add_accessor(t, 1, "SCALAR", std::nullopt, true);
    inputs_.emplace_back(times, accessor);
    return accessor;
  }

  Document& d_;
  Json samplers_ = Json::array();
  Json channels_ = Json::array();
  std::vector<std::pair<std::vector<double>, int>> inputs_;
};

std::vector<float> flat(const std::vector<Eigen::Vector3d>& values) {
  std::vector<float> out;
  for (const Eigen::Vector3d& v : values)
    for (int c = 0; c < 3; ++c) out.push_back(static_cast<float>(v[c]));
  return out;
}

// x y z w: glTF's order.
std::vector<float> flat(const std::vector<Eigen::Quaterniond>& values) {
  std::vector<float> out;
  for (const Eigen::Quaterniond& q : values)
    for (double c : {q.x(), q.y(), q.z(), q.w()}) out.push_back(static_cast<float>(c));
  return out;
}

template <class Value>
void add_track(AnimationBuilder& a, int node, const char* path, const RawTrack<Value>& track) {
  constexpr int components = std::is_same_v<Value, Eigen::Quaterniond> ? 4 : 3;
  if (!track.empty()) a.add(node, path, track.interpolation, track.times, flat(track.values), components);
}

void add_track_clip(Document& d, const RawTrackClip& clip) {
  AnimationBuilder a(d);
  for (std::size_t j = 0; j < clip.joints.size(); ++j) {
    const int node = static_cast<int>(j);
    add_track(a, node, "translation", clip.joints[j].translation);
    add_track(a, node, "rotation", clip.joints[j].rotation);
    add_track(a, node, "scale", clip.joints[j].scale);
  }
  a.finish(clip.name);
}

bool has_channel(std::span<const Channel> channels, bool rotation) {
  return std::any_of(channels.begin(), channels.end(), [&](Channel c) { return is_rotation(c) == rotation; });
}

// The channel clip's pose at every frame, as LINEAR tracks: glTF's LINEAR rotation is the shortest-path slerp
// that ChannelClip playback does between frames.
void add_channel_clip(Document& d, const Skeleton& skeleton, const ChannelClip& clip) {
  const int n = skeleton.joint_count();
  if (clip.layout.joint_count() != n)
    throw std::invalid_argument("write_glb: a channel clip's layout does not fit the skeleton");
  std::vector<double> times(clip.frame_count);
  for (int f = 0; f < clip.frame_count; ++f) times[f] = f * clip.frame_time;
  std::vector<RawTrack<Eigen::Quaterniond>> rotations(n, {TrackInterpolation::Linear, times, {}});
  std::vector<RawTrack<Eigen::Vector3d>> translations(n, {TrackInterpolation::Linear, times, {}});
  Pose pose(n);
  for (int f = 0; f < clip.frame_count; ++f) {
    pose_from_channels(skeleton, clip.layout, clip.frame(f), pose);
    for (int j = 0; j < n; ++j) {
      std::vector<Eigen::Quaterniond>& keys = rotations[j].values;
      Eigen::Quaterniond q = pose.rotations[j];
      // Neighbouring keys in one hemisphere, so that any player's slerp takes the short way.
      if (!keys.empty() && keys.back().dot(q) < 0.0) q.coeffs() = -q.coeffs();
      keys.push_back(q);
      translations[j].values.push_back(pose.translations[j]);
    }
  }
  AnimationBuilder a(d);
  for (int j = 0; j < n; ++j) {
    if (has_channel(clip.layout.channels(j), false)) add_track(a, j, "translation", translations[j]);
    if (has_channel(clip.layout.channels(j), true)) add_track(a, j, "rotation", rotations[j]);
  }
  a.finish(clip.name);
}

// ---- The GLB container ----

void append_u32(std::string& out, std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); }

void append_chunk(std::string& out, std::string data, char pad, std::uint32_t type) {
  data.append((4 - data.size() % 4) % 4, pad);
  append_u32(out, static_cast<std::uint32_t>(data.size()));
  append_u32(out, type);
  out += data;
}

std::string glb(const std::string& json, const std::string& bin) {
  std::string chunks;
  append_chunk(chunks, json, ' ', 0x4E4F534A);                    // "JSON"
  if (!bin.empty()) append_chunk(chunks, bin, '\0', 0x004E4942);  // "BIN\0"
  std::string out = "glTF";
  append_u32(out, 2);
  append_u32(out, static_cast<std::uint32_t>(12 + chunks.size()));
  return out + chunks;
}

}  // namespace

std::string format_glb(const Skeleton& skeleton, std::span<const SkinnedMesh> meshes, std::span<const Clip> clips) {
  Document d;
  d.json["asset"] = {{"version", "2.0"}, {"generator", "Marionette"}};
  d.json["scene"] = 0;
  add_joint_nodes(d, skeleton);
  std::vector<int> roots = skeleton.roots();

  std::vector<SkinGroup> groups;
  const std::vector<int> group_of = group_meshes(meshes, groups);
  for (const SkinGroup& g : groups) add_skin(d, g);
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    Json mesh = mesh_json(d, meshes[m], groups[group_of[m]]);  // adds accessors: not inside push_back's call
    d.array("meshes").push_back(std::move(mesh));
    d.array("nodes").push_back({{"name", meshes[m].name}, {"mesh", m}, {"skin", group_of[m]}});
    roots.push_back(Document::last(d.json["nodes"]));
  }
  d.json["scenes"] = Json::array({{{"nodes", roots}}});

  for (const Clip& clip : clips) {
    if (const ChannelClip* channels = clip.channels())
      add_channel_clip(d, skeleton, *channels);
    else
      add_track_clip(d, *clip.tracks());
  }
  if (!d.bin.empty()) {
    d.bin.append((4 - d.bin.size() % 4) % 4, '\0');
    d.json["buffers"] = Json::array({{{"byteLength", d.bin.size()}}});
  }
  return glb(d.json.dump(-1, ' ', false, Json::error_handler_t::replace), d.bin);
}

void write_glb(const std::filesystem::path& path, const Skeleton& skeleton, std::span<const SkinnedMesh> meshes,
               std::span<const Clip> clips) {
  write_file_atomically(path, format_glb(skeleton, meshes, clips));
}

}  // namespace marionette
