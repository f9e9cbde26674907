#pragma once
// The course format: NAME.bvh (skeleton and motion) and three files beside it that skin a mesh to it.
// - NAME.bvhobj, OBJ text: "v x y z" vertices, "f" faces of vertex indices counted from 1 in any of OBJ's
//   forms ("a", "a/b", "a//c", "a/b/c"; a negative index counts back from the last vertex so far, as in OBJ),
//   n-gons fan-triangulated; every other statement of OBJ (vn, vt, g, o, s, usemtl, mtllib, #...) is ignored,
//   and a line that starts with no OBJ keyword is an error (a file that is no OBJ is blamed on itself).
// - NAME.names: one joint name of NAME.bvh per line.
// - NAME.weights: one line per vertex of NAME.bvhobj, in order: a count n, then n pairs "<k>.<digits> w",
//   where the integer part k of the first number selects a line of NAME.names counted from the end (k = 0 is
//   the last name) and w >= 0 is that joint's weight. Weights are renormalised to sum to 1 (with a warning);
//   a vertex needs one weight above 0.
// Blank lines are skipped in all three; lines end in LF, CRLF or CR. The bind pose is the BVH rest pose
// (every channel zero, joints at their OFFSETs): B_i is its joint-to-model transform, the inverse binds are
// B_i^-1, no normalisation. Every malformed input throws InputError "FILE:LINE:COL: expected X, found Y".
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "marionette/skeleton/skeleton.hpp"
#include "marionette/skinning/skinned_mesh.hpp"

namespace marionette {

struct CourseFiles {
  std::filesystem::path bvh;      // NAME.bvh
  std::filesystem::path mesh;     // NAME.bvhobj
  std::filesystem::path names;    // NAME.names
  std::filesystem::path weights;  // NAME.weights
};

// The three files beside NAME.bvh when all three exist; a BVH without all of them is plain motion (with a
// warning in `warnings` when only some are there).
std::optional<CourseFiles> find_course_files(const std::filesystem::path& bvh, std::vector<std::string>& warnings);

// NAME.bvhobj skinned to `skeleton` (NAME.bvh's), validated, named NAME. Warnings (renormalised weights,
// more than 8 influences) go to `warnings`.
SkinnedMesh read_course_mesh(const Skeleton& skeleton, const CourseFiles& files, std::vector<std::string>& warnings);

// The three parsers on text, `file` naming it in messages (for tests and fuzzing).
struct CourseObj {
  std::vector<Eigen::Vector3f> positions;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};
CourseObj parse_course_obj(std::string_view text, std::string_view file);
// The skeleton joint of each line.
std::vector<int> parse_course_names(std::string_view text, std::string_view file, const Skeleton& skeleton,
                                    std::string_view skeleton_file);
// Each vertex's influences, by skeleton joint; `name_joints` from parse_course_names, `mesh_file` names the
// OBJ in messages about the vertex count.
std::vector<std::vector<Influence>> parse_course_weights(std::string_view text, std::string_view file,
                                                         std::span<const int> name_joints, std::size_t vertex_count,
                                                         std::string_view mesh_file);

}  // namespace marionette
