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
  double fps = 30.0;        // frames sampled from the clip, 0, 1/fps, ... up to its duration
  bool plant_feet = true;   // hold each target foot where a source contact began until it ends
  bool hand_goals = false;  // draw the hands to the source's (RetargetJob::hand_goals)
};

// A clip retargeted as it plays (the app), and baked by retarget_clip: the source's foot contacts are found
// once, over the clip's frames at options.fps; then each sample retargets the source's pose at that time and,
// while the nearest frame has a source foot in contact, holds the target's foot where it was retargeted at
// that contact's first frame. Keeps pointers to the rig and the clip, which must outlive it.
class RetargetPlayer {
 public:
  // Throws as retarget_clip does.
  RetargetPlayer(const RetargetRig& rig, const Clip& clip, const RetargetClipOptions& options);

  int frame_count() const { return static_cast<int>(contacts_[0].size()); }
  double fps() const { return options_.fps; }
  // The source's, per foot (left, right) and frame.
  const std::array<std::vector<char>, 2>& contacts() const { return contacts_; }
  // The target's pose at `time`, clamped to the clip, into `output` (written whole).
  void sample(double time, Pose& output);

 private:
  const RetargetRig* rig_;
  ClipPlayer player_;
  RetargetClipOptions options_;
  double duration_;
  std::array<std::vector<char>, 2> contacts_;
  std::array<std::vector<int>, 2> contact_start_;  // per frame in contact: the contact's first frame
  std::array<int, 2> planted_from_{-1, -1};        // the first frame of the contact each plant holds
  std::array<FootPlant, 2> plants_;
  Pose source_, scratch_;
  RetargetWorkspace workspace_;
};

struct RetargetedFrames {
  RawPoseKeys keys;                           // one linear key per frame, poses of rig.target
  std::array<std::vector<char>, 2> contacts;  // the source's, per foot (left, right) and frame
};

// Throws std::invalid_argument as baked_frame_count (animation/bake.hpp) does for too many frames, or when the
// clip does not fit rig.source.
RetargetedFrames retarget_clip(const RetargetRig& rig, const Clip& clip, const RetargetClipOptions& options);

}  // namespace marionette
