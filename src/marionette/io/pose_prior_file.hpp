#pragma once
// Pose prior files (PRIOR.json, `marionette prior learn`): the model kind, its style and training rig, the
// feature layout (joints, roles, body parts, reference rotations) and the model's numbers, written with round-trip
// precision. Reading checks every size and number: text that is not JSON gets FILE:LINE:COL, a field that is
// missing or wrong "FILE: PATH: expected X, found Y" (InputError).
#include <filesystem>
#include <string>
#include <string_view>

#include "marionette/pose_prior/pose_prior.hpp"

namespace marionette {

// Version 2: the GPLVM in parts (each with its features, kernel and active set) and each layout joint's body
// part. Version 1 files (one GPLVM over every feature) still read, as one part named "body"; their joints'
// parts come from their roles (the legs' without one). Version 3: what another rig aligns to
// (pose_features.hpp): the mean pose's body frame and hips, and each joint's rotations and bone there. Earlier
// files bind to their own rig only.
inline constexpr int kPosePriorFileVersion = 3;
inline constexpr int kMaxPriorJoints = 1024;
inline constexpr int kMaxPriorActivePoses = 4096;  // per GPLVM part
inline constexpr int kMaxPriorParts = 16;

std::string format_pose_prior(const PosePrior& prior);
PosePrior parse_pose_prior(std::string_view text, std::string_view file);
PosePrior read_pose_prior(const std::filesystem::path& path);
void write_pose_prior(const std::filesystem::path& path, const PosePrior& prior);  // atomic

}  // namespace marionette
