#pragma once
// A triangle mesh bound to a skeleton: per vertex up to 8 joint influences at a fixed stride, and each
// joint's inverse bind matrix B_i^-1 (model space to the joint's space at bind time).
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "marionette/math/transform.hpp"

namespace marionette {

constexpr int kMaxInfluences = 8;

struct SkinnedMesh {
  std::string name;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;  // one per vertex (validate_skinned_mesh computes them when absent)
  std::vector<Eigen::Vector2f> uvs;      // one per vertex, or empty
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from the front
  // Influences of vertex v at [v * influences_per_vertex, (v + 1) * influences_per_vertex): heaviest first,
  // unused slots with weight 0 and joint 0.
  int influences_per_vertex = 1;
  std::vector<std::uint16_t> joints;
  std::vector<float> weights;
  // One per skeleton joint; glTF and FBX bind matrices may scale or shear.
  std::vector<Transform> inverse_bind;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t joint_count() const { return inverse_bind.size(); }
  std::span<const std::uint16_t> vertex_joints(std::size_t v) const {
    return std::span(joints).subspan(v * influences_per_vertex, influences_per_vertex);
  }
  std::span<const float> vertex_weights(std::size_t v) const {
    return std::span(weights).subspan(v * influences_per_vertex, influences_per_vertex);
  }
};

// What is wrong with a mesh, naming the mesh, the vertex or triangle and the value ("mesh \"NAME\": vertex 3:
// ..."); nullopt when nothing is. The readers in io/ report it as an InputError naming their file.
using MeshProblem = std::optional<std::string>;

// One (joint, weight) pair as a file lists it, before packing.
struct Influence {
  int joint = 0;
  float weight = 0.0f;
};

// Packs per-vertex influence lists of any length (as glTF JOINTS_n/WEIGHTS_n sets or FBX clusters give them)
// into the mesh's fixed stride: influences_per_vertex becomes the longest list after dropping zero weights,
// at most 8. A longer list keeps its 8 heaviest (one warning for the mesh); validate_skinned_mesh then
// renormalises. The problem: a joint index outside [0, 65535], a weight that is not finite, or a list count
// that is not the vertex count.
[[nodiscard]] MeshProblem set_influences(SkinnedMesh& mesh, std::span<const std::vector<Influence>> per_vertex,
                                         std::vector<std::string>& warnings);

// Checks a mesh as an importer built it and normalises it in place, appending one warning per kind of repair:
// - weights are renormalised to sum to 1 (warned when a sum is off by more than 1e-3) and sorted heaviest
//   first; an unused slot (weight 0) gets joint 0 whatever index it had;
// - normals are renormalised; missing normals are computed (area_weighted_normals), and so is any zero one
//   (warned).
// The problem, for: a joint index past inverse_bind with non-zero weight, a negative weight or a vertex whose
// weights are all 0, NaN or infinite data, a triangle index past the vertex count, and attribute arrays of the
// wrong size.
[[nodiscard]] MeshProblem validate_skinned_mesh(SkinnedMesh& mesh, std::vector<std::string>& warnings);

// Smooth vertex normals: the sum of the normals of the triangles around each vertex weighted by their areas,
// normalised. A vertex that no triangle of non-zero area touches gets +z.
std::vector<Eigen::Vector3f> area_weighted_normals(std::span<const Eigen::Vector3f> positions,
                                                   std::span<const std::array<std::uint32_t, 3>> triangles);

}  // namespace marionette
