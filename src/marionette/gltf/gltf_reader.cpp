#include "marionette/gltf/gltf_reader.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <span>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "marionette/gltf/gltf_accessor.hpp"
#include "marionette/gltf/gltf_document.hpp"
#include "marionette/gltf/gltf_draco.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/imported_mesh.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/json_input.hpp"
#include "marionette/io/unique_names.hpp"
#include "marionette/math/decompose.hpp"

namespace marionette {
namespace {

using gltf::AccessorRule;
using gltf::Elements;
using gltf::Normalization;
using gltf::Source;

constexpr int kByte = TINYGLTF_COMPONENT_TYPE_BYTE;
constexpr int kUnsignedByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
constexpr int kShort = TINYGLTF_COMPONENT_TYPE_SHORT;
constexpr int kUnsignedShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
constexpr int kUnsignedInt = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

// What each use of an accessor allows: glTF 2.0's tables, widened by KHR_mesh_quantization (integer
// positions, normals, texture coordinates, translations and scales).
const AccessorRule kPositions{
    {TINYGLTF_TYPE_VEC3}, {kFloat, kByte, kUnsignedByte, kShort, kUnsignedShort}, Normalization::Either};
const AccessorRule kNormals{{TINYGLTF_TYPE_VEC3}, {kFloat, kByte, kShort}, Normalization::Required};
const AccessorRule kTexcoords{
    {TINYGLTF_TYPE_VEC2}, {kFloat, kByte, kUnsignedByte, kShort, kUnsignedShort}, Normalization::Either};
const AccessorRule kJoints{{TINYGLTF_TYPE_VEC4}, {kUnsignedByte, kUnsignedShort}, Normalization::Never};
const AccessorRule kWeights{{TINYGLTF_TYPE_VEC4}, {kFloat, kUnsignedByte, kUnsignedShort}, Normalization::Required};
const AccessorRule kIndices{
    {TINYGLTF_TYPE_SCALAR}, {kUnsignedByte, kUnsignedShort, kUnsignedInt}, Normalization::Never};
const AccessorRule kInverseBinds{{TINYGLTF_TYPE_MAT4}, {kFloat}, Normalization::Never};
const AccessorRule kTimes{{TINYGLTF_TYPE_SCALAR}, {kFloat}, Normalization::Never};
const AccessorRule kVectors{
    {TINYGLTF_TYPE_VEC3}, {kFloat, kByte, kUnsignedByte, kShort, kUnsignedShort}, Normalization::Either};
const AccessorRule kRotations{
    {TINYGLTF_TYPE_VEC4}, {kFloat, kByte, kUnsignedByte, kShort, kUnsignedShort}, Normalization::Required};

constexpr std::string_view kDraco = "KHR_draco_mesh_compression";
constexpr std::uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kBinChunk = 0x004E4942;   // "BIN\0"

std::string warning(const Source& source, std::string_view path, std::string_view message) {
  return fmt::format("{}: warning: {}: {}", source.file, path, message);
}

// ---- Loading through tinygltf ----

// The reader needs no pixels; tinygltf calls this for embedded images instead of decoding them.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

// Debian's tinygltf, built without draco, rejects an index accessor without a bufferView, which every
// draco-compressed primitive has (its indices are in the draco data). It gets the JSON with those primitives'
// "indices" removed; DracoPrimitive supplies them. Returns whether there were any (`doc` passed check_document).
bool remove_draco_indices(nlohmann::json& doc) {
  bool removed = false;
  const auto meshes = doc.find("meshes");
  if (meshes == doc.end()) return false;
  for (nlohmann::json& mesh : *meshes) {
    const auto primitives = mesh.find("primitives");
    if (primitives == mesh.end()) continue;
    for (nlohmann::json& primitive : *primitives)
      if (const auto extensions = primitive.find("extensions");
          extensions != primitive.end() && extensions->contains(kDraco))
        removed = primitive.erase("indices") > 0 || removed;
  }
  return removed;
}

std::uint32_t u32_at(std::string_view bytes, std::size_t offset) {
  std::uint32_t v;
  std::memcpy(&v, bytes.data() + offset, 4);
  return v;
}

// The JSON chunk of a GLB, after checking the header and the chunk lengths against the bytes there: tinygltf
// 2.7 reads a BIN chunk that ends at the declared length 8 bytes past it.
std::string_view glb_json_chunk(std::string_view glb, const std::string& file) {
  const auto fail = [&](std::string_view expected, const std::string& found) {
    throw InputError(fmt::format("{}: GLB header: expected {}, found {}", file, expected, found));
  };
  if (glb.size() < 20) fail("at least 20 bytes", fmt::format("{} bytes", glb.size()));
  const std::uint32_t version = u32_at(glb, 4), length = u32_at(glb, 8);
  const std::uint32_t json_length = u32_at(glb, 12), json_type = u32_at(glb, 16);
  if (version != 2) fail("version 2", std::to_string(version));
  if (length > glb.size() || length < 20)
    fail(fmt::format("a length from 20 to the file's {} bytes", glb.size()), std::to_string(length));
  if (json_type != kJsonChunk || json_length > length - 20)
    fail(fmt::format("a JSON chunk within the {} bytes", length),
         fmt::format("a chunk of type 0x{:08x} and {} bytes", json_type, json_length));
  const std::uint32_t rest = length - 20 - json_length;
  if (rest > 0) {
    const std::size_t at = 20 + static_cast<std::size_t>(json_length);
    if (rest < 8) fail("a BIN chunk header after the JSON chunk", fmt::format("{} bytes", rest));
    const std::uint32_t bin_length = u32_at(glb, at), bin_type = u32_at(glb, at + 4);
    if (bin_type != kBinChunk || bin_length > rest - 8)
      fail(fmt::format("a BIN chunk within the {} bytes", length),
           fmt::format("a chunk of type 0x{:08x} and {} bytes at byte {}", bin_type, bin_length, at));
  }
  return glb.substr(20, json_length);
}

void append_u32(std::string& out, std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); }

// The GLB (checked by glb_json_chunk) with its JSON chunk replaced: lengths updated, padded with spaces to 4
// bytes as the spec says.
std::string glb_with_json(std::string_view glb, std::string_view old_json, std::string json) {
  json.append((4 - json.size() % 4) % 4, ' ');
  const std::string_view rest = glb.substr(20 + old_json.size());
  std::string out(glb.substr(0, 8));
  append_u32(out, static_cast<std::uint32_t>(20 + json.size() + rest.size()));
  append_u32(out, static_cast<std::uint32_t>(json.size()));
  out.append(glb.substr(16, 4));
  out += json;
  out += rest;
  return out;
}

// GLB: what starts with its magic, and a file named .glb unless it starts as JSON text (so that one of 0 to 3
// bytes fails on its header).
bool is_glb(std::string_view bytes, std::string_view file) {
  if (bytes.substr(0, 4) == "glTF") return true;
  std::string extension = std::filesystem::path(file).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::size_t first = bytes.find_first_not_of(" \t\r\n");
  return extension == ".glb" && (first == std::string_view::npos || bytes[first] != '{');
}

std::vector<std::string> lines(std::string_view text) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    if (end > begin) out.emplace_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

// tinygltf's first error line, without nlohmann's "[json.exception.parse_error.101] " tag.
std::string first_problem(std::string_view err) {
  const std::vector<std::string> problems = lines(err);
  if (problems.empty()) return "no reason given";
  const std::string& first = problems.front();
  if (first.rfind("[json.exception.", 0) == 0 && first.find("] ") != std::string::npos)
    return first.substr(first.find("] ") + 2);
  return first;
}

// The model tinygltf reads from `bytes`, after the checks it lacks: the JSON's nesting and the values it would
// drop or coerce (check_document), and the files its buffers name, which are all it may open (BufferFiles).
tinygltf::Model load_model(std::string_view bytes, const std::string& file, const std::filesystem::path& base_dir,
                           std::vector<std::string>& warnings) {
  if (bytes.size() > std::numeric_limits<unsigned int>::max())
    throw InputError(fmt::format("{}: expected a glTF file under 4 GiB, found {} bytes", file, bytes.size()));
  const bool glb = is_glb(bytes, file);
  const std::string_view json_text = glb ? glb_json_chunk(bytes, file) : bytes;
  check_json_nesting(json_text, file);
  // Text that is not JSON is tinygltf's to report.
  nlohmann::json doc = nlohmann::json::parse(json_text.begin(), json_text.end(), nullptr, false);
  std::string rewritten;
  if (!doc.is_discarded()) {
    gltf::check_document(doc, file);
    if (remove_draco_indices(doc)) rewritten = glb ? glb_with_json(bytes, json_text, doc.dump()) : doc.dump();
  }
  gltf::BufferFiles buffer_files(doc, base_dir, file);
  const std::string_view input = rewritten.empty() ? bytes : std::string_view(rewritten);
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skip_image, nullptr);
  loader.SetFsCallbacks(buffer_files.callbacks());
  tinygltf::Model model;
  std::string err, warn;
  const auto length = static_cast<unsigned int>(input.size());
  const bool ok =
      glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(input.data()),
                                        length, buffer_files.base())
          : loader.LoadASCIIFromString(&model, &err, &warn, input.data(), length, buffer_files.base());
  for (const std::string& w : lines(warn)) warnings.push_back(fmt::format("{}: warning: {}", file, w));
  if (!ok)
    throw InputError(fmt::format("{}: expected a glTF 2.0 {} file, found one tinygltf rejects: {}", file,
                                 glb ? "GLB" : "JSON", first_problem(err)));
  return model;
}

// ---- Checks of the node graph ----

bool is_harmless_extension(const std::string& name) {
  // Materials, textures and lights change how a mesh looks, not where its vertices are.
  for (std::string_view prefix : {"KHR_materials_", "KHR_texture_", "KHR_lights_", "EXT_texture_"})
    if (name.rfind(prefix, 0) == 0) return true;
  return name == kDraco || name == "KHR_mesh_quantization";
}

void check_required_extensions(const Source& source) {
  const auto& required = source.model.extensionsRequired;
  for (std::size_t i = 0; i < required.size(); ++i)
    if (!is_harmless_extension(required[i]))
      source.fail(fmt::format("extensionsRequired[{}]", i),
                  "an extension this reader supports (KHR_draco_mesh_compression, KHR_mesh_quantization, materials, "
                  "textures, lights)",
                  fmt::format("\"{}\"", required[i]));
}

void check_index(const Source& source, int index, std::size_t count, std::string_view what, const std::string& path) {
  if (index < 0 || static_cast<std::size_t>(index) >= count)
    source.fail(path, fmt::format("a {} index below {}", what, count), std::to_string(index));
}

// Every node's mesh and skin, and every skin's joints, name something that exists; a skin lists a node once.
void check_references(const Source& source) {
  const tinygltf::Model& m = source.model;
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    const tinygltf::Node& node = m.nodes[n];
    if (node.mesh != -1) check_index(source, node.mesh, m.meshes.size(), "mesh", fmt::format("nodes[{}].mesh", n));
    if (node.skin != -1) check_index(source, node.skin, m.skins.size(), "skin", fmt::format("nodes[{}].skin", n));
  }
  // The last skin that listed each node: one array for all skins, as there may be thousands of each.
  std::vector<std::size_t> listed_by(m.nodes.size(), m.skins.size());
  for (std::size_t s = 0; s < m.skins.size(); ++s) {
    const std::vector<int>& joints = m.skins[s].joints;
    for (std::size_t k = 0; k < joints.size(); ++k) {
      const std::string path = fmt::format("skins[{}].joints[{}]", s, k);
      check_index(source, joints[k], m.nodes.size(), "node", path);
      if (listed_by[joints[k]] == s) source.fail(path, "each joint once", fmt::format("node {} again", joints[k]));
      listed_by[joints[k]] = s;
    }
    if (joints.empty()) source.fail(fmt::format("skins[{}].joints", s), "at least one joint", "none");
  }
}

// Each node's parent (-1 for a root), after checking that children name existing nodes and that no node has
// two parents. With one parent at most, a walk down from the roots cannot meet a cycle.
std::vector<int> node_parents(const Source& source) {
  const auto& nodes = source.model.nodes;
  std::vector<int> parent(nodes.size(), -1);
  for (std::size_t n = 0; n < nodes.size(); ++n)
    for (std::size_t k = 0; k < nodes[n].children.size(); ++k) {
      const int child = nodes[n].children[k];
      const std::string path = fmt::format("nodes[{}].children[{}]", n, k);
      check_index(source, child, nodes.size(), "node", path);
      if (child == static_cast<int>(n)) source.fail(path, "another node", "the node itself");
      if (parent[child] != -1)
        source.fail(path, "a node with one parent",
                    fmt::format("node {}, already a child of node {}", child, parent[child]));
      parent[child] = static_cast<int>(n);
    }
  return parent;
}

// The root above `node`; fails where climbing meets a cycle instead (nodes outside every scene can form one).
int root_of(const Source& source, const std::vector<int>& parents, int node) {
  const int start = node;
  for (std::size_t steps = 0; parents[node] != -1; ++steps) {
    if (steps == parents.size())
      source.fail(fmt::format("nodes[{}]", start), "a node whose ancestors end at a root", "a cycle above it");
    node = parents[node];
  }
  return node;
}

// Appends the tree under `root`, depth first, parents before children, children in their listed order.
void append_tree(const tinygltf::Model& model, int root, std::vector<int>& order, std::vector<bool>& included) {
  std::vector<int> stack{root};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    order.push_back(n);
    included[n] = true;
    const auto& children = model.nodes[n].children;
    stack.insert(stack.end(), children.rbegin(), children.rend());
  }
}

std::vector<int> scene_roots(const Source& source, const std::vector<int>& parents) {
  const tinygltf::Model& m = source.model;
  std::vector<int> roots;
  if (m.scenes.empty()) {
    for (std::size_t n = 0; n < m.nodes.size(); ++n)
      if (parents[n] == -1) roots.push_back(static_cast<int>(n));
    return roots;
  }
  const int scene = m.defaultScene >= 0 ? m.defaultScene : 0;
  check_index(source, scene, m.scenes.size(), "scene", "scene");
  roots = m.scenes[scene].nodes;
  std::vector<bool> listed(m.nodes.size(), false);
  for (std::size_t k = 0; k < roots.size(); ++k) {
    const std::string path = fmt::format("scenes[{}].nodes[{}]", scene, k);
    check_index(source, roots[k], m.nodes.size(), "node", path);
    if (parents[roots[k]] != -1)
      source.fail(path, "a root node", fmt::format("node {}, a child of node {}", roots[k], parents[roots[k]]));
    if (listed[roots[k]]) source.fail(path, "each root once", fmt::format("node {} again", roots[k]));
    listed[roots[k]] = true;
  }
  return roots;
}

// The nodes that make the skeleton, parents first: the default scene's trees, then the trees holding joints of
// the skins its mesh nodes use (BrainStem.glb keeps its joints outside the scene).
std::vector<int> skeleton_nodes(const Source& source, const std::vector<int>& parents) {
  const tinygltf::Model& m = source.model;
  std::vector<int> order;
  std::vector<bool> included(m.nodes.size(), false);
  for (int root : scene_roots(source, parents)) append_tree(m, root, order, included);
  for (std::size_t i = 0; i < order.size(); ++i) {
    const tinygltf::Node& node = m.nodes[order[i]];
    if (node.mesh == -1 || node.skin == -1) continue;
    for (int joint : m.skins[node.skin].joints)
      if (!included[joint]) append_tree(m, root_of(source, parents, joint), order, included);
  }
  return order;
}

// ---- The skeleton ----

// T R S from a column-major node matrix. Fails for a projective last row or shear, which no joint's
// translation, rotation and scale can hold.
TrsDecomposition decompose(const Source& source, const std::vector<double>& m, const std::string& path) {
  const Eigen::Matrix4d matrix = Eigen::Map<const Eigen::Matrix4d>(m.data());
  const Eigen::RowVector4d last = matrix.row(3);
  if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6)
    source.fail(path, "an affine matrix (last row 0 0 0 1)",
                fmt::format("last row {} {} {} {}", last[0], last[1], last[2], last[3]));
  const TrsDecomposition trs = decompose_affine(matrix);
  // Exporters write float matrices: a TRS one rebuilds to about 1e-7.
  if (trs.residual > 1e-4)
    source.fail(path, "a matrix of translation, rotation and scale",
                fmt::format("one with shear (TRS rebuilds it to {:.3g} only)", trs.residual));
  return trs;
}

// glTF's [x, y, z, w], normalised; fails for a zero one. `path` gives the JSON path, built only for a message.
template <class Path>
Eigen::Quaterniond unit_quaternion(const Source& source, std::span<const double> xyzw, const Path& path) {
  const Eigen::Quaterniond q(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
  if (!(q.norm() > 1e-6)) source.fail(path(), "a unit quaternion", fmt::format("[{}]", fmt::join(xyzw, ", ")));
  return q.normalized();
}

TrsDecomposition node_rest_transform(const Source& source, int index) {
  const tinygltf::Node& node = source.model.nodes[index];
  const std::string path = fmt::format("nodes[{}]", index);
  const auto check_size = [&](const std::vector<double>& v, std::size_t size, const char* name) {
    if (!v.empty() && v.size() != size)
      source.fail(path + "." + name, fmt::format("{} numbers", size), std::to_string(v.size()));
  };
  check_size(node.matrix, 16, "matrix");
  check_size(node.translation, 3, "translation");
  check_size(node.rotation, 4, "rotation");
  check_size(node.scale, 3, "scale");
  if (!node.matrix.empty()) {
    if (!node.translation.empty() || !node.rotation.empty() || !node.scale.empty())
      source.fail(path, "either a matrix or translation, rotation and scale", "both");
    return decompose(source, node.matrix, path + ".matrix");
  }
  TrsDecomposition t;
  if (!node.translation.empty()) t.translation = Eigen::Vector3d(node.translation.data());
  if (!node.rotation.empty()) t.rotation = unit_quaternion(source, node.rotation, [&] { return path + ".rotation"; });
  if (!node.scale.empty()) t.scale = Eigen::Vector3d(node.scale.data());
  return t;
}

// A node that only carries a skinned mesh: glTF ignores its transform, so it is no joint.
bool is_skinned_mesh_leaf(const tinygltf::Model& m, int n, const std::vector<bool>& is_skin_joint) {
  const tinygltf::Node& node = m.nodes[n];
  return node.mesh != -1 && node.skin != -1 && node.children.empty() && !is_skin_joint[n];
}

// Builds the skeleton from `order`; returns each node's joint, or -1 for nodes that are none.
std::vector<int> build_skeleton(const Source& source, const std::vector<int>& order, const std::vector<int>& parents,
                                Skeleton& skeleton, std::vector<std::string>& warnings) {
  const tinygltf::Model& m = source.model;
  std::vector<bool> is_skin_joint(m.nodes.size(), false);
  for (const tinygltf::Skin& skin : m.skins)
    for (int j : skin.joints) is_skin_joint[j] = true;
  std::vector<int> joint_of_node(m.nodes.size(), -1);
  UniqueNames names;
  for (int n : order) {
    if (is_skinned_mesh_leaf(m, n, is_skin_joint)) continue;
    const std::string& given = m.nodes[n].name;
    Joint joint;
    // An unnamed node is called by its JSON path, as assimp calls it.
    joint.name = names.take(given.empty() ? fmt::format("nodes[{}]", n) : given);
    if (!given.empty() && joint.name != given)
      warnings.push_back(warning(source, fmt::format("nodes[{}].name", n),
                                 fmt::format("\"{}\" is used twice; this joint is \"{}\"", given, joint.name)));
    joint.parent = parents[n] == -1 ? -1 : joint_of_node[parents[n]];
    const TrsDecomposition rest = node_rest_transform(source, n);
    joint.offset = rest.translation;
    joint.rest_rotation = rest.rotation;
    joint.rest_scale = rest.scale;
    joint_of_node[n] = skeleton.add_joint(std::move(joint));
  }
  return joint_of_node;
}

// ---- Meshes ----

// A skin as its meshes use it: skin joint k is skeleton joint joints[k]; one inverse bind matrix per skeleton
// joint (identity for joints the skin does not list).
struct SkinBinding {
  std::vector<int> joints;
  std::vector<Transform> inverse_bind;
};

Transform affine_from_column_major(const Source& source, std::span<const double> m, const std::string& path) {
  if (std::abs(m[3]) > 1e-6 || std::abs(m[7]) > 1e-6 || std::abs(m[11]) > 1e-6 || std::abs(m[15] - 1.0) > 1e-6)
    source.fail(path, "affine matrices (last row 0 0 0 1)",
                fmt::format("last row {} {} {} {}", m[3], m[7], m[11], m[15]));
  Transform t;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) t.matrix()(r, c) = m[static_cast<std::size_t>(4 * c + r)];
  return t;
}

SkinBinding read_skin(const Source& source, int index, const std::vector<int>& joint_of_node, int joint_count) {
  const tinygltf::Skin& skin = source.model.skins[index];
  const std::string path = fmt::format("skins[{}].inverseBindMatrices", index);
  SkinBinding binding;
  gltf::count_decoded(source, static_cast<std::uint64_t>(joint_count) * sizeof(Transform),
                      fmt::format("{} inverse bind matrices", joint_count), fmt::format("skins[{}]", index));
  binding.inverse_bind.assign(joint_count, Transform::Identity());
  for (int node : skin.joints) binding.joints.push_back(joint_of_node[node]);
  // Without inverseBindMatrices each is the identity (glTF 2.0, 3.7.3).
  if (skin.inverseBindMatrices == -1) return binding;
  const Elements& matrices = gltf::read_accessor(source, skin.inverseBindMatrices, kInverseBinds, path);
  if (matrices.count() < skin.joints.size())
    source.fail(path, fmt::format("{} matrices, one per joint", skin.joints.size()), std::to_string(matrices.count()));
  for (std::size_t k = 0; k < skin.joints.size(); ++k)
    binding.inverse_bind[binding.joints[k]] =
        affine_from_column_major(source, matrices[k], fmt::format("{} element {}", path, k));
  return binding;
}

// Reads a primitive's attributes from its accessors, or from its draco data for those the extension
// compresses.
class AttributeReader {
 public:
  AttributeReader(const Source& source, const tinygltf::Primitive& primitive, std::string path)
      : source_(source), primitive_(primitive), path_(std::move(path)) {
    if (const auto it = primitive.extensions.find(std::string(kDraco)); it != primitive.extensions.end())
      draco_.emplace(source, it->second, path_);
  }

  const std::string& path() const { return path_; }
  std::string attribute_path(const std::string& name) const { return path_ + ".attributes." + name; }
  bool has(const std::string& name) const { return primitive_.attributes.count(name) != 0; }

  const Elements& read(const std::string& name, const AccessorRule& rule) const {
    const int index = primitive_.attributes.at(name);
    const std::string at = attribute_path(name);
    if (!draco_ || !draco_->compresses(name)) return gltf::read_accessor(source_, index, rule, at);
    const std::vector<std::uint8_t> bytes =
        draco_->attribute_bytes(name, gltf::checked_accessor(source_, index, rule, at));
    return draco_values_[name] = gltf::read_decoded_accessor(source_, index, rule, at, bytes);
  }

  // An attribute other than POSITION, which must have POSITION's count.
  const Elements& read_per_vertex(const std::string& name, const AccessorRule& rule, std::size_t vertex_count) const {
    const Elements& e = read(name, rule);
    if (e.count() != vertex_count)
      source_.fail(attribute_path(name), fmt::format("{} elements, as POSITION has", vertex_count),
                   std::to_string(e.count()));
    return e;
  }

  // Vertex indices as the primitive lists them: from the draco data, the indices accessor, or 0 .. n - 1.
  std::vector<std::uint32_t> indices(std::size_t vertex_count) const {
    std::vector<std::uint32_t> out;
    if (draco_) {
      out = draco_->triangle_indices();
    } else if (primitive_.indices == -1) {
      out.resize(vertex_count);
      std::iota(out.begin(), out.end(), 0u);
    } else {
      const Elements& e = gltf::read_accessor(source_, primitive_.indices, kIndices, path_ + ".indices");
      out.assign(e.values.begin(), e.values.end());
    }
    for (std::size_t k = 0; k < out.size(); ++k)
      if (out[k] >= vertex_count)
        source_.fail(path_ + ".indices", fmt::format("vertex indices below the vertex count {}", vertex_count),
                     fmt::format("{} at position {}", out[k], k));
    return out;
  }

  // Draco data holds triangles whatever the mode says.
  int mode() const { return draco_ ? TINYGLTF_MODE_TRIANGLES : primitive_.mode; }

 private:
  const Source& source_;
  const tinygltf::Primitive& primitive_;
  std::string path_;
  std::optional<gltf::DracoPrimitive> draco_;
  // The attributes decoded from the draco data, kept for the references read() returns.
  mutable std::map<std::string, Elements> draco_values_;
};

using Triangle = std::array<std::uint32_t, 3>;

// Triangles from TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN indices (glTF 2.0, 3.7.2.1).
std::vector<Triangle> triangles_from(const Source& source, int mode, const std::vector<std::uint32_t>& v,
                                     const std::string& path) {
  std::vector<Triangle> out;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (v.size() % 3 != 0) source.fail(path, "a multiple of 3 indices for TRIANGLES", std::to_string(v.size()));
    for (std::size_t i = 0; i + 2 < v.size(); i += 3) out.push_back({v[i], v[i + 1], v[i + 2]});
    return out;
  }
  for (std::size_t i = 0; i + 2 < v.size(); ++i) {
    const Triangle t = mode == TINYGLTF_MODE_TRIANGLE_STRIP ? Triangle{v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]}
                                                            : Triangle{v[i + 1], v[i + 2], v[0]};
    // Strips are joined by repeating indices; those triangles have no area.
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) out.push_back(t);
  }
  return out;
}

// Every JOINTS_n / WEIGHTS_n set, as skeleton joints and weights per vertex.
std::vector<std::vector<Influence>> skin_influences(const Source& source, const AttributeReader& reader,
                                                    const SkinBinding& skin, std::size_t vertex_count) {
  std::vector<std::vector<Influence>> per_vertex(vertex_count);
  for (int set = 0;; ++set) {
    const std::string joints_name = fmt::format("JOINTS_{}", set), weights_name = fmt::format("WEIGHTS_{}", set);
    const bool has_joints = reader.has(joints_name), has_weights = reader.has(weights_name);
    if (!has_joints && !has_weights) {
      if (set == 0)
        source.fail(reader.path() + ".attributes", "JOINTS_0 and WEIGHTS_0, as its node has a skin", "neither");
      return per_vertex;
    }
    if (has_joints != has_weights)
      source.fail(reader.path() + ".attributes", fmt::format("{} and {} together", joints_name, weights_name),
                  fmt::format("only {}", has_joints ? joints_name : weights_name));
    const Elements& joints = reader.read_per_vertex(joints_name, kJoints, vertex_count);
    const Elements& weights = reader.read_per_vertex(weights_name, kWeights, vertex_count);
    for (std::size_t v = 0; v < vertex_count; ++v)
      for (int c = 0; c < 4; ++c) {
        const double w = weights[v][c];
        // Float weights may be anything finite; glTF 2.0 (3.7.3.3) allows none below 0.
        if (w < 0.0)
          source.fail(fmt::format("{}[{}]", reader.attribute_path(weights_name), v), "weights of at least 0",
                      fmt::format("{} for its joint {}", w, joints[v][c]));
        if (w == 0.0) continue;
        const double j = joints[v][c];
        if (j >= static_cast<double>(skin.joints.size()))
          source.fail(reader.attribute_path(joints_name),
                      fmt::format("joint indices below the skin's joint count {}", skin.joints.size()),
                      fmt::format("{} at vertex {}", j, v));
        per_vertex[v].push_back({skin.joints[static_cast<std::size_t>(j)], static_cast<float>(w)});
      }
  }
}

std::vector<Eigen::Vector3f> vectors3(const Elements& e) {
  std::vector<Eigen::Vector3f> out(e.count());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Eigen::Vector3d(e[i].data()).cast<float>();
  return out;
}

std::vector<Eigen::Vector2f> vectors2(const Elements& e) {
  std::vector<Eigen::Vector2f> out(e.count());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Eigen::Vector2d(e[i].data()).cast<float>();
  return out;
}

std::string mesh_name(const tinygltf::Model& m, int node, int primitive) {
  const tinygltf::Node& n = m.nodes[node];
  const tinygltf::Mesh& mesh = m.meshes[n.mesh];
  // The node's name is the object's (Blender's outliner); the mesh's is its data block's.
  const std::string base = !n.name.empty() ? n.name : !mesh.name.empty() ? mesh.name : fmt::format("mesh_{}", n.mesh);
  return mesh.primitives.size() > 1 ? fmt::format("{}.{}", base, primitive) : base;
}

// Primitive `primitive_index` of node `node`'s mesh, bound to `skin`, or rigidly to the node's joint when it
// has none; checked and normalised (finish_imported_mesh). Returns nullopt for points and lines.
std::optional<SkinnedMesh> read_primitive(const Source& source, int node, int primitive_index, const SkinBinding* skin,
                                          const std::vector<int>& joint_of_node, int joint_count,
                                          std::vector<std::string>& warnings) {
  const int mesh_index = source.model.nodes[node].mesh;
  const tinygltf::Primitive& primitive = source.model.meshes[mesh_index].primitives[primitive_index];
  const std::string path = fmt::format("meshes[{}].primitives[{}]", mesh_index, primitive_index);
  if (primitive.mode < TINYGLTF_MODE_POINTS || primitive.mode > TINYGLTF_MODE_TRIANGLE_FAN)
    source.fail(path + ".mode", "a mode from 0 to 6", std::to_string(primitive.mode));
  const AttributeReader reader(source, primitive, path);
  if (reader.mode() < TINYGLTF_MODE_TRIANGLES) {
    warnings.push_back(warning(source, path, "points and lines are not skinned; left out"));
    return std::nullopt;
  }
  if (!primitive.targets.empty())
    warnings.push_back(warning(source, path, fmt::format("{} morph targets ignored", primitive.targets.size())));
  if (!reader.has("POSITION")) source.fail(path + ".attributes", "a POSITION attribute", "none");

  SkinnedMesh mesh;
  mesh.name = mesh_name(source.model, node, primitive_index);
  mesh.positions = vectors3(reader.read("POSITION", kPositions));
  const std::size_t n = mesh.positions.size();
  if (reader.has("NORMAL")) mesh.normals = vectors3(reader.read_per_vertex("NORMAL", kNormals, n));
  if (reader.has("TEXCOORD_0")) mesh.uvs = vectors2(reader.read_per_vertex("TEXCOORD_0", kTexcoords, n));
  mesh.triangles = triangles_from(source, reader.mode(), reader.indices(n), path + ".indices");

  std::vector<std::vector<Influence>> influences =
      skin ? skin_influences(source, reader, *skin, n)
           : std::vector<std::vector<Influence>>(n, {{joint_of_node[node], 1.0f}});
  // One matrix per skeleton joint in every mesh: thousands of meshes on thousands of joints add up.
  gltf::count_decoded(source, static_cast<std::uint64_t>(joint_count) * sizeof(Transform),
                      fmt::format("{} inverse bind matrices", joint_count), path);
  mesh.inverse_bind = skin ? skin->inverse_bind : std::vector<Transform>(joint_count, Transform::Identity());
  finish_imported_mesh(mesh, influences, source.file, warnings);
  return mesh;
}

std::vector<SkinnedMesh> read_meshes(const Source& source, const std::vector<int>& order,
                                     const std::vector<int>& joint_of_node, int joint_count,
                                     std::vector<std::string>& warnings) {
  const tinygltf::Model& m = source.model;
  std::vector<int> mesh_nodes;
  for (int n : order)
    if (m.nodes[n].mesh != -1) mesh_nodes.push_back(n);
  std::sort(mesh_nodes.begin(), mesh_nodes.end());
  std::vector<std::optional<SkinBinding>> skins(m.skins.size());
  std::vector<SkinnedMesh> meshes;
  for (int n : mesh_nodes) {
    const tinygltf::Node& node = m.nodes[n];
    const SkinBinding* skin = nullptr;
    if (node.skin != -1) {
      if (!skins[node.skin]) skins[node.skin] = read_skin(source, node.skin, joint_of_node, joint_count);
      skin = &*skins[node.skin];
    }
    const auto& primitives = m.meshes[node.mesh].primitives;
    for (std::size_t p = 0; p < primitives.size(); ++p) {
      std::optional<SkinnedMesh> mesh =
          read_primitive(source, n, static_cast<int>(p), skin, joint_of_node, joint_count, warnings);
      if (mesh) meshes.push_back(std::move(*mesh));
    }
  }
  return meshes;
}

// ---- Animations ----

TrackInterpolation interpolation_of(const Source& source, const std::string& name, const std::string& path) {
  if (name == "LINEAR" || name.empty()) return TrackInterpolation::Linear;
  if (name == "STEP") return TrackInterpolation::Step;
  if (name == "CUBICSPLINE") return TrackInterpolation::CubicSpline;
  source.fail(path, "LINEAR, STEP or CUBICSPLINE", fmt::format("\"{}\"", name));
}

// A sampler's key times and the count of output values they need.
struct SamplerKeys {
  TrackInterpolation interpolation;
  std::vector<double> times;
  std::size_t value_count;
};

SamplerKeys read_sampler_keys(const Source& source, const tinygltf::AnimationSampler& sampler,
                              const std::string& path) {
  SamplerKeys keys;
  keys.interpolation = interpolation_of(source, sampler.interpolation, path + ".interpolation");
  keys.times = gltf::read_accessor(source, sampler.input, kTimes, path + ".input").values;
  for (std::size_t k = 1; k < keys.times.size(); ++k)
    if (keys.times[k] < keys.times[k - 1])
      source.fail(path + ".input", "increasing key times",
                  fmt::format("{} after {} at key {}", keys.times[k], keys.times[k - 1], k));
  keys.value_count = keys.times.size() * (keys.interpolation == TrackInterpolation::CubicSpline ? 3 : 1);
  return keys;
}

const Elements& read_sampler_values(const Source& source, const tinygltf::AnimationSampler& sampler,
                                    const AccessorRule& rule, const SamplerKeys& keys, const std::string& path) {
  const Elements& values = gltf::read_accessor(source, sampler.output, rule, path + ".output");
  if (values.count() != keys.value_count)
    source.fail(path + ".output",
                fmt::format("{} values for {} {} keys", keys.value_count, keys.times.size(),
                            keys.interpolation == TrackInterpolation::CubicSpline ? "CUBICSPLINE" : "LINEAR or STEP"),
                std::to_string(values.count()));
  return values;
}

RawTrack<Eigen::Vector3d> vector_track(const SamplerKeys& keys, const Elements& values) {
  RawTrack<Eigen::Vector3d> track{keys.interpolation, keys.times, {}};
  for (std::size_t i = 0; i < values.count(); ++i) track.values.emplace_back(values[i].data());
  return track;
}

RawTrack<Eigen::Quaterniond> rotation_track(const Source& source, const SamplerKeys& keys, const Elements& values,
                                            const std::string& path) {
  RawTrack<Eigen::Quaterniond> track{keys.interpolation, keys.times, {}};
  for (std::size_t i = 0; i < values.count(); ++i) {
    const auto q = values[i];
    // Cubic tangents are not rotations; only key values are unit quaternions.
    const bool tangent = keys.interpolation == TrackInterpolation::CubicSpline && i % 3 != 1;
    track.values.push_back(tangent ? Eigen::Quaterniond(q[3], q[0], q[1], q[2]) : unit_quaternion(source, q, [&] {
      return fmt::format("{}.output element {}", path, i);
    }));
  }
  return track;
}

double last_key(const RawJointTracks& t) {
  double last = 0.0;
  if (!t.translation.empty()) last = std::max(last, t.translation.times.back());
  if (!t.rotation.empty()) last = std::max(last, t.rotation.times.back());
  if (!t.scale.empty()) last = std::max(last, t.scale.times.back());
  return last;
}

RawTrackClip read_animation(const Source& source, int index, const std::vector<int>& joint_of_node, int joint_count,
                            std::vector<std::string>& warnings) {
  const tinygltf::Animation& animation = source.model.animations[index];
  const std::string path = fmt::format("animations[{}]", index);
  RawTrackClip clip;
  clip.name = animation.name.empty() ? fmt::format("animation_{}", index) : animation.name;
  // Tracks for every joint in every animation: thousands of empty animations on thousands of joints add up.
  gltf::count_decoded(source, static_cast<std::uint64_t>(joint_count) * sizeof(RawJointTracks),
                      fmt::format("tracks for {} joints", joint_count), path);
  clip.joints.resize(joint_count);
  int morph_channels = 0, unplaced_channels = 0;
  for (std::size_t c = 0; c < animation.channels.size(); ++c) {
    const tinygltf::AnimationChannel& channel = animation.channels[c];
    const std::string channel_path = fmt::format("{}.channels[{}]", path, c);
    check_index(source, channel.sampler, animation.samplers.size(), "sampler", channel_path + ".sampler");
    const std::string& property = channel.target_path;
    if (property == "weights") {
      ++morph_channels;
      continue;
    }
    if (property != "translation" && property != "rotation" && property != "scale")
      source.fail(channel_path + ".target.path", "translation, rotation, scale or weights",
                  fmt::format("\"{}\"", property));
    // A channel without a node is for an extension to place (glTF 2.0, 3.11.3).
    if (channel.target_node == -1) continue;
    check_index(source, channel.target_node, source.model.nodes.size(), "node", channel_path + ".target.node");
    const int joint = joint_of_node[channel.target_node];
    if (joint < 0) {
      ++unplaced_channels;
      continue;
    }
    const std::string sampler_path = fmt::format("{}.samplers[{}]", path, channel.sampler);
    const tinygltf::AnimationSampler& sampler = animation.samplers[channel.sampler];
    const SamplerKeys keys = read_sampler_keys(source, sampler, sampler_path);
    RawJointTracks& tracks = clip.joints[joint];
    const bool repeated = property == "translation" ? !tracks.translation.empty()
                          : property == "rotation"  ? !tracks.rotation.empty()
                                                    : !tracks.scale.empty();
    if (repeated)
      warnings.push_back(
          warning(source, channel_path,
                  fmt::format("a second {} channel for node {}; this one is used", property, channel.target_node)));
    if (property == "rotation")
      tracks.rotation = rotation_track(
          source, keys, read_sampler_values(source, sampler, kRotations, keys, sampler_path), sampler_path);
    else if (property == "translation")
      tracks.translation = vector_track(keys, read_sampler_values(source, sampler, kVectors, keys, sampler_path));
    else
      tracks.scale = vector_track(keys, read_sampler_values(source, sampler, kVectors, keys, sampler_path));
  }
  if (morph_channels > 0)
    warnings.push_back(warning(source, path, fmt::format("{} morph-target weights channels ignored", morph_channels)));
  if (unplaced_channels > 0)
    warnings.push_back(warning(source, path,
                               fmt::format("{} channels animate nodes outside the skeleton (skinned mesh nodes or "
                                           "nodes of other scenes); ignored",
                                           unplaced_channels)));
  for (const RawJointTracks& t : clip.joints) clip.duration = std::max(clip.duration, last_key(t));
  return clip;
}

}  // namespace

GltfFile parse_gltf(std::string_view bytes, std::string_view file, const std::filesystem::path& base_dir) {
  GltfFile out;
  const tinygltf::Model model = load_model(bytes, std::string(file), base_dir, out.warnings);
  std::uint64_t file_bytes = bytes.size();
  for (const tinygltf::Buffer& buffer : model.buffers) file_bytes += buffer.data.size();
  const Source source{.model = model, .file = std::string(file), .file_bytes = file_bytes};
  check_required_extensions(source);
  check_references(source);
  const std::vector<int> parents = node_parents(source);
  const std::vector<int> order = skeleton_nodes(source, parents);
  const std::vector<int> joint_of_node = build_skeleton(source, order, parents, out.skeleton, out.warnings);
  const int joint_count = out.skeleton.joint_count();
  out.meshes = read_meshes(source, order, joint_of_node, joint_count, out.warnings);
  for (std::size_t a = 0; a < model.animations.size(); ++a)
    out.clips.push_back(read_animation(source, static_cast<int>(a), joint_of_node, joint_count, out.warnings));
  return out;
}

GltfFile read_gltf(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  return parse_gltf(bytes, path.string(), path.parent_path());
}

}  // namespace marionette
