#include "marionette/skinning/skinned_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

namespace marionette {
namespace {

std::string mesh_label(const SkinnedMesh& mesh) { return fmt::format("mesh \"{}\"", mesh.name); }

template <class Vector>
std::string format_vector(const Vector& v) {
  std::string s = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += fmt::format("{}{}", i == 0 ? "" : ", ", v[i]);
  return s + ")";
}

template <class Vector>
MeshProblem require_finite(const SkinnedMesh& mesh, std::span<const Vector> values, std::string_view what) {
  for (std::size_t v = 0; v < values.size(); ++v)
    if (!values[v].allFinite())
      return fmt::format("{}: vertex {}: {} {} is not finite", mesh_label(mesh), v, what, format_vector(values[v]));
  return std::nullopt;
}

MeshProblem require_size(const SkinnedMesh& mesh, std::size_t size, std::size_t expected, std::string_view what) {
  if (size != expected)
    return fmt::format("{}: {} {} for {} vertices, expected {}", mesh_label(mesh), size, what, mesh.vertex_count(),
                       expected);
  return std::nullopt;
}

// One warning for all the vertices one repair touched, naming the first.
struct RepairCount {
  std::size_t count = 0;
  std::size_t first_vertex = 0;
  std::string first_value;

  template <class Describe>
  void add(std::size_t vertex, Describe&& describe) {
    if (count++ == 0) {
      first_vertex = vertex;
      first_value = describe();
    }
  }
  void warn(const SkinnedMesh& mesh, std::string_view what, std::string_view repair,
            std::vector<std::string>& warnings) const {
    if (count > 0)
      warnings.push_back(fmt::format("{}: warning: {} at {} vert{} (vertex {}: {}); {}", mesh_label(mesh), what, count,
                                     count == 1 ? "ex" : "ices", first_vertex, first_value, repair));
  }
};

MeshProblem validate_influences(SkinnedMesh& mesh, std::vector<std::string>& warnings) {
  const std::size_t stride = mesh.influences_per_vertex;
  RepairCount unnormalised;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const std::span<std::uint16_t> joints(mesh.joints.data() + v * stride, stride);
    const std::span<float> weights(mesh.weights.data() + v * stride, stride);
    for (std::size_t k = 0; k < stride; ++k) {
      if (!std::isfinite(weights[k]) || weights[k] < 0.0f)
        return fmt::format("{}: vertex {}: weight {} is not a finite number >= 0", mesh_label(mesh), v, weights[k]);
      if (weights[k] == 0.0f)
        joints[k] = 0;
      else if (joints[k] >= mesh.joint_count())
        return fmt::format("{}: vertex {}: joint {} out of range, the skeleton has {} joints", mesh_label(mesh), v,
                           joints[k], mesh.joint_count());
    }
    // Heaviest first: dual quaternion skinning flips every influence into the hemisphere of the first.
    std::array<std::size_t, kMaxInfluences> order{};
    std::iota(order.begin(), order.begin() + stride, std::size_t{0});
    std::stable_sort(order.begin(), order.begin() + stride,
                     [&](std::size_t a, std::size_t b) { return weights[a] > weights[b]; });
    std::array<std::uint16_t, kMaxInfluences> sorted_joints{};
    std::array<float, kMaxInfluences> sorted_weights{};
    double sum = 0.0;
    for (std::size_t k = 0; k < stride; ++k) {
      sorted_joints[k] = joints[order[k]];
      sorted_weights[k] = weights[order[k]];
      sum += sorted_weights[k];
    }
    if (sum == 0.0) return fmt::format("{}: vertex {}: every weight is 0", mesh_label(mesh), v);
    if (std::abs(sum - 1.0) > 1e-3) unnormalised.add(v, [&] { return fmt::format("sum {}", sum); });
    for (std::size_t k = 0; k < stride; ++k) {
      joints[k] = sorted_joints[k];
      weights[k] = static_cast<float>(sorted_weights[k] / sum);
    }
  }
  unnormalised.warn(mesh, "weights do not sum to 1", "renormalised", warnings);
  return std::nullopt;
}

void validate_normals(SkinnedMesh& mesh, std::vector<std::string>& warnings) {
  if (mesh.normals.empty()) {
    mesh.normals = area_weighted_normals(mesh.positions, mesh.triangles);
    return;
  }
  RepairCount zero;
  std::vector<Eigen::Vector3f> computed;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    Eigen::Vector3f& n = mesh.normals[v];
    if (n.squaredNorm() > std::numeric_limits<float>::min()) {
      n.normalize();
      continue;
    }
    if (computed.empty()) computed = area_weighted_normals(mesh.positions, mesh.triangles);
    zero.add(v, [&] { return format_vector(n); });
    n = computed[v];
  }
  zero.warn(mesh, "zero normal", "replaced by the smooth normal of the surface", warnings);
}

}  // namespace

MeshProblem set_influences(SkinnedMesh& mesh, std::span<const std::vector<Influence>> per_vertex,
                           std::vector<std::string>& warnings) {
  if (MeshProblem p = require_size(mesh, per_vertex.size(), mesh.vertex_count(), "influence lists")) return p;
  std::vector<std::vector<Influence>> kept(per_vertex.size());
  std::size_t stride = 1;
  RepairCount cut;
  for (std::size_t v = 0; v < per_vertex.size(); ++v) {
    for (const Influence& i : per_vertex[v]) {
      if (i.joint < 0 || i.joint > std::numeric_limits<std::uint16_t>::max())
        return fmt::format("{}: vertex {}: joint index {} out of range", mesh_label(mesh), v, i.joint);
      if (!std::isfinite(i.weight))
        return fmt::format("{}: vertex {}: weight {} is not finite", mesh_label(mesh), v, i.weight);
      if (i.weight != 0.0f) kept[v].push_back(i);
    }
    std::vector<Influence>& list = kept[v];
    if (list.size() > kMaxInfluences) {
      cut.add(v, [&] { return fmt::format("{} influences", list.size()); });
      std::partial_sort(list.begin(), list.begin() + kMaxInfluences, list.end(),
                        [](const Influence& a, const Influence& b) { return a.weight > b.weight; });
      list.resize(kMaxInfluences);
    }
    stride = std::max(stride, list.size());
  }
  cut.warn(mesh, fmt::format("more than {} influences", kMaxInfluences),
           fmt::format("kept the {} heaviest", kMaxInfluences), warnings);
  mesh.influences_per_vertex = static_cast<int>(stride);
  mesh.joints.assign(kept.size() * stride, 0);
  mesh.weights.assign(kept.size() * stride, 0.0f);
  for (std::size_t v = 0; v < kept.size(); ++v)
    for (std::size_t k = 0; k < kept[v].size(); ++k) {
      mesh.joints[v * stride + k] = static_cast<std::uint16_t>(kept[v][k].joint);
      mesh.weights[v * stride + k] = kept[v][k].weight;
    }
  return std::nullopt;
}

MeshProblem validate_skinned_mesh(SkinnedMesh& mesh, std::vector<std::string>& warnings) {
  if (mesh.influences_per_vertex < 1 || mesh.influences_per_vertex > kMaxInfluences)
    return fmt::format("{}: {} influences per vertex, expected 1 to {}", mesh_label(mesh), mesh.influences_per_vertex,
                       kMaxInfluences);
  if (mesh.joint_count() == 0 || mesh.joint_count() > std::size_t{std::numeric_limits<std::uint16_t>::max()} + 1)
    return fmt::format("{}: {} inverse bind matrices, expected 1 to 65536", mesh_label(mesh), mesh.joint_count());
  const std::size_t n = mesh.vertex_count();
  const std::size_t slots = n * mesh.influences_per_vertex;
  // The first problem found, in the order the checks read.
  for (MeshProblem p : {require_size(mesh, mesh.joints.size(), slots, "joint indices"),
                        require_size(mesh, mesh.weights.size(), slots, "weights"),
                        mesh.normals.empty() ? std::nullopt : require_size(mesh, mesh.normals.size(), n, "normals"),
                        mesh.uvs.empty() ? std::nullopt : require_size(mesh, mesh.uvs.size(), n, "uvs"),
                        require_finite<Eigen::Vector3f>(mesh, mesh.positions, "position"),
                        require_finite<Eigen::Vector3f>(mesh, mesh.normals, "normal"),
                        require_finite<Eigen::Vector2f>(mesh, mesh.uvs, "uv")})
    if (p) return p;
  for (std::size_t j = 0; j < mesh.joint_count(); ++j)
    if (!mesh.inverse_bind[j].matrix().allFinite())
      return fmt::format("{}: the inverse bind matrix of joint {} is not finite", mesh_label(mesh), j);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t i : mesh.triangles[t])
      if (i >= n)
        return fmt::format("{}: triangle {}: vertex index {} past the vertex count {}", mesh_label(mesh), t, i, n);

  if (MeshProblem p = validate_influences(mesh, warnings)) return p;
  validate_normals(mesh, warnings);
  return std::nullopt;
}

std::vector<Eigen::Vector3f> area_weighted_normals(std::span<const Eigen::Vector3f> positions,
                                                   std::span<const std::array<std::uint32_t, 3>> triangles) {
  // (b - a) x (c - a) is the triangle's normal times twice its area: summing it weights by area.
  std::vector<Eigen::Vector3d> sums(positions.size(), Eigen::Vector3d::Zero());
  for (const auto& t : triangles) {
    for (std::uint32_t i : t)
      if (i >= positions.size()) throw std::out_of_range("area_weighted_normals: vertex index past the end");
    const Eigen::Vector3d a = positions[t[0]].cast<double>();
    const Eigen::Vector3d n = (positions[t[1]].cast<double>() - a).cross(positions[t[2]].cast<double>() - a);
    for (std::uint32_t i : t) sums[i] += n;
  }
  std::vector<Eigen::Vector3f> normals(positions.size());
  for (std::size_t v = 0; v < sums.size(); ++v) {
    const double length = sums[v].norm();
    normals[v] = length > 0.0 ? Eigen::Vector3f((sums[v] / length).cast<float>()) : Eigen::Vector3f::UnitZ();
  }
  return normals;
}

}  // namespace marionette
