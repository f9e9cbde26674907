#pragma once
// glTF 2.0 binary (.glb) output of a character, for Blender, three.js and read_gltf.
#include <filesystem>
#include <span>
#include <string>

#include "marionette/animation/clip.hpp"
#include "marionette/skeleton/skeleton.hpp"
#include "marionette/skinning/skinned_mesh.hpp"

namespace marionette {

// The GLB bytes:
//  - each joint a node (indices as in the skeleton) with its rest translation, rotation and scale; end sites
//    are left out (glTF has no bone tips);
//  - each mesh a primitive of its own mesh, on a root node of its own after the joints, with POSITION, NORMAL,
//    TEXCOORD_0 (when it has uvs), JOINTS_0/WEIGHTS_0 and JOINTS_1/WEIGHTS_1 when it has more than 4
//    influences; meshes with the same inverse bind matrices share a skin, which lists the joints they use and
//    those with a bind matrix other than the identity;
//  - each clip an animation: keyframe tracks as they are, channel clips sampled at their frame times into LINEAR
//    rotation tracks (joints with rotation channels) and translation tracks (joints with position channels).
//    Clips without any track are left out, as glTF requires a channel.
std::string format_glb(const Skeleton& skeleton, std::span<const SkinnedMesh> meshes, std::span<const Clip> clips);

// Writes format_glb atomically: a temporary file beside `path`, then a rename.
void write_glb(const std::filesystem::path& path, const Skeleton& skeleton, std::span<const SkinnedMesh> meshes,
               std::span<const Clip> clips);

}  // namespace marionette
