#include "marionette/skinning/synthetic_skin.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include "marionette/math/transform.hpp"

namespace marionette {
namespace {

Eigen::Vector3f random_point(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  return {u(rng), u(rng), u(rng)};
}

}  // namespace

SkinnedMesh synthetic_skinned_mesh(std::size_t vertices, int joints, int influences, std::uint32_t seed) {
  if (influences < 1 || influences > kMaxInfluences || joints < influences)
    throw std::invalid_argument("synthetic_skinned_mesh: need 1 <= influences <= min(8, joints)");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> weight(0.01f, 1.0f);
  SkinnedMesh mesh;
  mesh.name = "synthetic";
  mesh.influences_per_vertex = influences;
  mesh.inverse_bind.assign(joints, Transform::Identity());
  std::vector<std::uint16_t> all(joints);
  std::iota(all.begin(), all.end(), std::uint16_t{0});
  for (std::size_t v = 0; v < vertices; ++v) {
    mesh.positions.push_back(random_point(rng));
    Eigen::Vector3f n = random_point(rng);
    while (n.squaredNorm() < 1e-2f) n = random_point(rng);
    mesh.normals.push_back(n.normalized());
    // The first `influences` of a partial shuffle: distinct joints.
    for (int k = 0; k < influences; ++k) {
      std::swap(all[k], all[std::uniform_int_distribution<int>(k, joints - 1)(rng)]);
      mesh.joints.push_back(all[k]);
      mesh.weights.push_back(weight(rng));
    }
  }
  std::vector<std::string> warnings;
  if (const MeshProblem problem = validate_skinned_mesh(mesh, warnings))
    throw std::logic_error("synthetic_skinned_mesh: " + *problem);
  return mesh;
}

std::vector<Transform> random_rigid_transforms(int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Transform> out;
  for (int i = 0; i < count; ++i) {
    // Shoemake's uniform rotation from three uniform numbers.
    const double u1 = u(rng), a = 2 * kPi * u(rng), b = 2 * kPi * u(rng);
    const Eigen::Quaterniond q(std::sqrt(u1) * std::cos(b), std::sqrt(1 - u1) * std::sin(a),
                               std::sqrt(1 - u1) * std::cos(a), std::sqrt(u1) * std::sin(b));
    Transform t = Transform::Identity();
    t.linear() = q.toRotationMatrix();
    t.translation() = random_point(rng).cast<double>();
    out.push_back(t);
  }
  return out;
}

}  // namespace marionette
