#pragma once
// Meshes and poses built in code for the skinning tests, and both implementations behind one call. Meshes are
// bound to one joint (or two, for the cylinder) with identity inverse binds unless said otherwise.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "marionette/math/transform.hpp"
#include "marionette/skinning/packed_skin.hpp"
#include "marionette/skinning/reference_skinning.hpp"
#include "marionette/skinning/skinned_mesh.hpp"
#include "marionette/skinning/skinning_job.hpp"

namespace marionette::testing {

inline SkinnedMesh bind_to_one_joint(SkinnedMesh mesh) {
  mesh.influences_per_vertex = 1;
  mesh.joints.assign(mesh.vertex_count(), 0);
  mesh.weights.assign(mesh.vertex_count(), 1.0f);
  mesh.inverse_bind.assign(1, Transform::Identity());
  return mesh;
}

// The unit cube [0, 1]^3. `shared`: 8 corners and a centre vertex per face (4 triangles a face, so that every
// corner sees each of its faces with the same area); otherwise each face has its own 4 vertices (flat
// shading).
inline SkinnedMesh cube(bool shared) {
  SkinnedMesh mesh;
  mesh.name = shared ? "shared cube" : "flat cube";
  const auto index = [&](const Eigen::Vector3f& p) -> std::uint32_t {
    if (shared)
      for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        if (mesh.positions[i] == p) return static_cast<std::uint32_t>(i);
    mesh.positions.push_back(p);
    return static_cast<std::uint32_t>(mesh.positions.size() - 1);
  };
  const int square[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};  // counter-clockwise seen from +axis
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      std::uint32_t q[4];
      Eigen::Vector3f centre = Eigen::Vector3f::Zero();
      for (int i = 0; i < 4; ++i) {
        const auto& [du, dv] = square[side == 1 ? i : 3 - i];
        Eigen::Vector3f c;
        c[axis] = static_cast<float>(side);
        c[u] = static_cast<float>(du);
        c[v] = static_cast<float>(dv);
        q[i] = index(c);
        centre += c / 4.0f;
      }
      if (shared) {
        const std::uint32_t middle = index(centre);
        for (int i = 0; i < 4; ++i) mesh.triangles.push_back({q[i], q[(i + 1) % 4], middle});
      } else {
        mesh.triangles.push_back({q[0], q[1], q[2]});
        mesh.triangles.push_back({q[0], q[2], q[3]});
      }
    }
  return bind_to_one_joint(std::move(mesh));
}

// The unit sphere: an icosahedron with each triangle split in four `subdivisions` times, projected outwards.
inline SkinnedMesh icosphere(int subdivisions) {
  SkinnedMesh mesh;
  mesh.name = "icosphere";
  const float g = static_cast<float>(std::numbers::phi);
  for (const auto& [a, b] : {std::pair{-1.0f, g}, {1.0f, g}, {-1.0f, -g}, {1.0f, -g}})
    for (const Eigen::Vector3f& p : {Eigen::Vector3f(a, b, 0), Eigen::Vector3f(0, a, b), Eigen::Vector3f(b, 0, a)})
      mesh.positions.push_back(p.normalized());
  // The 20 faces: the triples of mutually nearest vertices (edge length 2 before normalising).
  const float edge2 = (mesh.positions[0] - mesh.positions[3]).squaredNorm() * 1.01f;
  for (std::uint32_t a = 0; a < 12; ++a)
    for (std::uint32_t b = a + 1; b < 12; ++b)
      for (std::uint32_t c = b + 1; c < 12; ++c) {
        const auto& pa = mesh.positions[a];
        const auto& pb = mesh.positions[b];
        const auto& pc = mesh.positions[c];
        if ((pa - pb).squaredNorm() > edge2 || (pb - pc).squaredNorm() > edge2 || (pc - pa).squaredNorm() > edge2)
          continue;
        // Counter-clockwise seen from outside.
        if ((pb - pa).cross(pc - pa).dot(pa + pb + pc) > 0)
          mesh.triangles.push_back({a, b, c});
        else
          mesh.triangles.push_back({a, c, b});
      }
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto [it, added] = midpoints.try_emplace(std::minmax(a, b), 0);
      if (added) {
        mesh.positions.push_back((mesh.positions[a] + mesh.positions[b]).normalized());
        it->second = static_cast<std::uint32_t>(mesh.positions.size() - 1);
      }
      return it->second;
    };
    std::vector<std::array<std::uint32_t, 3>> split;
    for (const auto& [a, b, c] : mesh.triangles) {
      const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      split.insert(split.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    mesh.triangles = std::move(split);
  }
  return bind_to_one_joint(std::move(mesh));
}

// A cylinder of radius 1 along x from 0 to 2: `rings` rings of `segments` vertices (ring i at x = 2 i /
// (rings - 1)), radial normals, no caps. Joint 0 sits at the origin and joint 1 at x = 1, both unrotated at
// bind time; the weight of joint 1 rises smoothly from 0 at x = 0.5 to 1 at x = 1.5, so the middle ring has
// 0.5 each.
inline SkinnedMesh two_bone_cylinder(int rings, int segments) {
  SkinnedMesh mesh;
  mesh.name = "cylinder";
  for (int i = 0; i < rings; ++i) {
    const double x = 2.0 * i / (rings - 1);
    const double t = std::clamp(x - 0.5, 0.0, 1.0);
    const float w1 = static_cast<float>(t * t * (3.0 - 2.0 * t));
    for (int s = 0; s < segments; ++s) {
      const double phi = 2.0 * kPi * s / segments;
      mesh.positions.push_back(Eigen::Vector3d(x, std::cos(phi), std::sin(phi)).cast<float>());
      mesh.normals.push_back(Eigen::Vector3d(0.0, std::cos(phi), std::sin(phi)).cast<float>());
      mesh.joints.insert(mesh.joints.end(), {0, 1});
      mesh.weights.insert(mesh.weights.end(), {1.0f - w1, w1});
    }
  }
  for (int i = 0; i + 1 < rings; ++i)
    for (int s = 0; s < segments; ++s) {
      const auto at = [&](int ring, int segment) {
        return static_cast<std::uint32_t>(ring * segments + segment % segments);
      };
      mesh.triangles.push_back({at(i, s), at(i + 1, s), at(i + 1, s + 1)});
      mesh.triangles.push_back({at(i, s), at(i + 1, s + 1), at(i, s + 1)});
    }
  mesh.influences_per_vertex = 2;
  mesh.inverse_bind = {Transform::Identity(), Transform(Eigen::Translation3d(-1.0, 0.0, 0.0))};
  return mesh;
}

inline Eigen::Vector3d random_vector(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return {u(rng), u(rng), u(rng)};
}

// Rotations about random axes by at most `max_angle`, translations in [-1, 1]^3. Blends of rotations this
// close stay well conditioned, so that single-precision normals keep their digits (blending opposite
// rotations collapses the cofactor, and the direction of a tiny normal is noise).
inline std::vector<Transform> moderate_pose(int joints, std::uint32_t seed, double max_angle = kPi / 2) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-max_angle, max_angle);
  std::vector<Transform> pose;
  for (int j = 0; j < joints; ++j) {
    Transform m(Eigen::AngleAxisd(angle(rng), random_vector(rng).normalized()));
    m.translation() = random_vector(rng);
    pose.push_back(m);
  }
  return pose;
}

// moderate_pose with each matrix scaling its axes by 0.5 to 2 and shearing by up to 0.3 first.
inline std::vector<Transform> stretched_pose(int joints, std::uint32_t seed, double max_angle = kPi / 2) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> scale(0.5, 2.0), shear(-0.3, 0.3);
  std::vector<Transform> pose = moderate_pose(joints, seed + 1, max_angle);
  for (Transform& m : pose) {
    Eigen::Matrix3d stretch = Eigen::Matrix3d::Identity();
    stretch(0, 1) = shear(rng);
    stretch(1, 2) = shear(rng);
    m.linear() = m.linear() * stretch * Eigen::Vector3d(scale(rng), scale(rng), scale(rng)).asDiagonal();
  }
  return pose;
}

enum class Implementation { Reference, Fast };

struct Skinned {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3d> normals;
};

inline Skinned skin(Implementation implementation, SkinningMethod method, const SkinnedMesh& mesh,
                    std::span<const Transform> matrices, int threads = 1) {
  Skinned out{std::vector<Eigen::Vector3d>(mesh.vertex_count()), std::vector<Eigen::Vector3d>(mesh.vertex_count())};
  if (implementation == Implementation::Reference) {
    reference_skinning(method, mesh, matrices, out.positions, out.normals);
    return out;
  }
  const PackedSkin packed(mesh);
  std::vector<Eigen::Vector3f> positions(mesh.vertex_count()), normals(mesh.vertex_count());
  if (!SkinningJob{method, matrices, &packed, positions, normals, threads}.run())
    throw std::logic_error("SkinningJob::run failed");
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    out.positions[v] = positions[v].cast<double>();
    out.normals[v] = normals[v].cast<double>();
  }
  return out;
}

// The largest distance between corresponding points, relative to the largest |expected| (at least 1).
inline double relative_error(std::span<const Eigen::Vector3d> actual, std::span<const Eigen::Vector3d> expected) {
  double error = 0.0, scale = 1.0;
  for (std::size_t v = 0; v < expected.size(); ++v) {
    error = std::max(error, (actual[v] - expected[v]).norm());
    scale = std::max(scale, expected[v].norm());
  }
  return error / scale;
}

}  // namespace marionette::testing
