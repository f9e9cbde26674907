#pragma once
// A whole clip retargeted (RetargetJob at every frame), with the feet planted while the source's are in
// contact with the ground.
#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "marionette/animation/clip.hpp"
#include "marionette/animation/keys.hpp"
#include "marionette/retarget/retarget_job.hpp"

namespace marionette {

// A foot is in contact while it moves slower than this many leg lengths a second along the ground (walking
// feet swing at 2 to 5) within this many leg lengths of the ground (the height it is at or below a tenth of
// the clip): a loose height, so that feet resting above it (CMU 01_01 jumps onto a step) count and only a foot
// lifted high (a kick, a knee raised in place) does not.
inline constexpr double kContactHeight = 0.5;
inline constexpr double kContactSpeed = 0.6;
inline constexpr double kShortestContact = 0.05;  // seconds

// Per frame, whether a foot at these positions (one per frame, 1/fps apart) is in contact: height along `up`
// and horizontal speed (central differences) against the thresholds above, contacts shorter than
// kShortestContact dropped.
std::vector<char> foot_contacts(std::span<const Eigen::Vector3d> positions, const Eigen::Vector3d& up,
                                double leg_length, double fps);

struct RetargetClipOptions {
  double fps = 30.0;       // frames sampled from the clip, 0, 1/fps, ... up to its duration
  bool plant_feet = true;  // hold each target foot where a source contact began until it ends
};

struct RetargetedFrames {
  RawPoseKeys keys;                           // one linear key per frame, poses of rig.target
  std::array<std::vector<char>, 2> contacts;  // the source's, per foot (left, right) and frame
};

// Throws std::invalid_argument as baked_frame_count (animation/bake.hpp) does for too many frames, or when the
// clip does not fit rig.source.
RetargetedFrames retarget_clip(const RetargetRig& rig, const Clip& clip, const RetargetClipOptions& options);

}  // namespace marionette
