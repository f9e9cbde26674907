#pragma once
// Random skinned meshes and poses, for benchmarks and tests.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "marionette/math/transform.hpp"
#include "marionette/skinning/skinned_mesh.hpp"

namespace marionette {

// `vertices` points in [-1, 1]^3 with random unit normals, each bound to `influences` distinct random joints
// of `joints` (influences <= joints) with random weights, validated (normalised, heaviest first); identity
// inverse binds and no triangles. Deterministic for a seed.
SkinnedMesh synthetic_skinned_mesh(std::size_t vertices, int joints, int influences, std::uint32_t seed);

// Uniformly random rotations, translations in [-1, 1]^3.
std::vector<Transform> random_rigid_transforms(int count, std::uint32_t seed);

}  // namespace marionette
