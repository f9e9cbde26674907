#pragma once
// FBX and COLLADA characters through assimp: the node hierarchy as a skeleton, skinned meshes, and
// animations as keyframe clips. Only this library links assimp; its headers stay out of this one.
//
// - Skeleton: every node of the scene, assimp's root node first, in depth-first order (parent before
//   child), bones or not: the scene root, rig groups, mesh nodes, FBX nulls, cameras and lights all keep
//   their place so that every bone's ancestry is exact. FBX pivot helpers ("NAME_$AssimpFbx$_Rotation" and
//   the like) are folded by assimp into their node (AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS off), pivots and
//   pre/post-rotations included, so each FBX model is one joint with its own name: that keeps joint names
//   identical across files of one rig (walk.fbx onto arnaud.fbx). A repeated node name gets "_2", "_3", ...
//   with a warning; bones and animation channels name the first node of that name, as assimp resolves them.
// - Rest transform: the node's matrix split into translation, rotation and scale (a shearing matrix is
//   approximated, with a warning).
// - Meshes: triangles only (assimp triangulates polygons; points and lines are dropped with a warning),
//   normals where the file has them (else validate_skinned_mesh computes them), the first uv set as assimp
//   gives it (v up, origin bottom left). aiBone offset matrices are the inverse binds; joints without a bone
//   in a mesh get the inverse of their rest-pose transform; vertices no bone weighs, and every vertex of a
//   mesh without bones, follow the mesh's own node rigidly (inverse bind identity). A skinned mesh instanced
//   by several nodes is read once.
// - Animations: one keyframe clip each, LINEAR (assimp's keys are linear; rotations slerp), key times in
//   seconds = ticks / mTicksPerSecond (25 when the file gives 0). Outside its keys a track holds its first
//   or last key, which is what aiAnimBehaviour_DEFAULT and _CONSTANT amount to in assimp's importers;
//   _LINEAR and _REPEAT are not representable and warn. Mesh and morph animation channels are ignored.
// - Units as the file gives them, except where assimp applies them itself: its COLLADA importer multiplies
//   the root node by <unit meter> (and turns Z_UP to Y_UP), so a posed COLLADA character is in metres (the
//   offsets below the root and the mesh positions stay in file units). FBX stays in file units; its
//   UnitScaleFactor (centimetres per unit) is reported.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "marionette/animation/raw_track_clip.hpp"
#include "marionette/io/child_process.hpp"
#include "marionette/skeleton/skeleton.hpp"
#include "marionette/skinning/skinned_mesh.hpp"

namespace marionette {

struct AssimpScene {
  Skeleton skeleton;
  std::vector<SkinnedMesh> meshes;  // validated by validate_skinned_mesh
  std::vector<RawTrackClip> clips;
  std::optional<double> unit_scale_factor;  // FBX GlobalSettings UnitScaleFactor, when the file has one
  std::vector<std::string> warnings;        // "FILE: warning: ..."
};

// Whether read_assimp is the reader for files ending in `extension` (lower case, with the dot): ".fbx",
// ".dae", the formats tested on real files. read_assimp itself takes anything assimp imports.
bool is_assimp_extension(std::string_view extension);

// Imports in a child process (child_process.hpp) under `limits`, since assimp is not hardened: a file that
// crashes it (assertions, segfaults), makes it run past the time limit or exhaust its memory ends the child,
// not the caller. Throws InputError "FILE: expected ..., found ..." for an unreadable file, assimp's import
// errors (with its message), data that does not fit together (a bone naming no node, keys out of order) and
// a child that did not come back ("expected an FBX file that assimp can import, found one that crashed it
// (signal 11, SIGSEGV)").
AssimpScene read_assimp(const std::filesystem::path& path, const ChildLimits& limits = {});
// The import itself, in this process: what the child runs.
AssimpScene import_assimp_in_process(const std::filesystem::path& path);

}  // namespace marionette
