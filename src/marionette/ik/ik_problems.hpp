#pragma once
// Standard inverse-kinematics problems on any humanoid, shared by `marionette bench ik` and the Google
// Benchmarks: targets taken from a randomly turned copy of the start pose, so they are reachable.
#include <cstdint>
#include <string_view>
#include <vector>

#include "marionette/ik/ik_solve_job.hpp"

namespace marionette {

struct IkProblem {
  Pose start;
  std::vector<IkEffector> effectors;
  int chain_length = 0;
  bool solve_root_translation = false;
};

// The first joint whose name holds `part` ("hand", "foot") on that side (LeftHand, Hand_L, l_hand, ...), or
// -1; fingers, thumbs and end joints are passed over.
int find_limb(const Skeleton& skeleton, std::string_view part, bool left);

// One effector, the left hand, turned by `ancestors` ancestors (7 on the built-in character: 21 DOFs).
// Throws std::invalid_argument when the skeleton has no left hand.
// `layout`: the skeleton's BVH channels or null, as IkSolveJob::layout.
IkProblem arm_chain_problem(const Skeleton& skeleton, const ChannelLayout* layout, const Pose& start, int ancestors,
                            std::uint32_t seed);
// Hands and feet, every ancestor up to the root plus the root's translation.
IkProblem full_body_problem(const Skeleton& skeleton, const ChannelLayout* layout, const Pose& start,
                            std::uint32_t seed);

// The job that solves `problem` to `tolerance` (at most 1000 iterations) into `out`, through `workspace`;
// all of them must outlive it.
IkSolveJob ik_problem_job(const Skeleton& skeleton, const ChannelLayout* layout, const IkProblem& problem,
                          double tolerance, IkWorkspace& workspace, Pose& out);

}  // namespace marionette
