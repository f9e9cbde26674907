#pragma once
// Motion capture with missing markers: a clip's frames solved one after another so that a few joints (the
// markers: hips, head, hands and feet, say) reach where a reference motion puts them, each frame starting from
// the last frame's solution (the first from `start`), optionally with a pose prior filling in the rest of the
// body. The reference frames are on the same skeleton.
#include <span>
#include <vector>

#include "marionette/ik/ik_solve_job.hpp"

namespace marionette {

struct EffectorTrackingJob {
  const Skeleton* skeleton = nullptr;
  const ChannelLayout* layout = nullptr;
  std::span<const Pose> reference;  // the frames whose marker positions are the targets
  std::span<const int> markers;     // joints
  const Pose* start = nullptr;      // the first frame's start
  const IkPosePrior* prior = nullptr;
  double prior_weight = 1.0;
  IkOptions options;

  std::vector<Pose>* output = nullptr;                    // one pose per reference frame
  std::vector<std::vector<double>>* residuals = nullptr;  // optional: per frame, per marker

  bool validate() const;
  bool run() const;
};

// The mean distance between the model-space positions of `joints` (empty: every joint) in two pose sequences,
// frame by frame (the MPJPE of pose estimation), in the skeleton's units. A rig whose root is a ground marker
// below the hips (Bandai's joint_Root) measures the body: the hips and the joints below them.
double mean_joint_position_error(const Skeleton& skeleton, std::span<const Pose> a, std::span<const Pose> b,
                                 std::span<const int> joints = {});
// The joint and every joint below it.
std::vector<int> joint_subtree(const Skeleton& skeleton, int joint);

}  // namespace marionette
