#include "marionette/ik/ik_problems.hpp"

#include <algorithm>
#include <cctype>
#include <random>
#include <stdexcept>
#include <string>

#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool on_side(const std::string& name, bool left) {
  const char letter = left ? 'l' : 'r';
  return name.find(left ? "left" : "right") != std::string::npos || name.ends_with(std::string("_") + letter) ||
         name.starts_with(std::string(1, letter) + "_");
}

// Turns the first `chain` rotatable ancestors of `effector` (0: all) by up to `degrees` about each axis.
void perturb(const Skeleton& s, const ChannelLayout* layout, int effector, int chain, double degrees, std::mt19937& rng,
             Pose& pose) {
  std::uniform_real_distribution<double> angle(-degrees * kDegreesToRadians, degrees * kDegreesToRadians);
  int j = s.joint(effector).parent;
  for (int count = 0; j >= 0 && (chain <= 0 || count < chain); ++count, j = s.joint(j).parent) {
    if (!ik_can_rotate(layout, j)) continue;
    const EulerOrder order = editing_order(layout, j);
    const auto i = static_cast<std::size_t>(j);
    pose.rotations[i] = euler_to_quaternion(
        quaternion_to_euler(pose.rotations[i], order) + Eigen::Vector3d(angle(rng), angle(rng), angle(rng)), order);
  }
}

void targets_from(const Skeleton& s, const Pose& goal, std::vector<IkEffector>& effectors) {
  std::vector<Transform> model(static_cast<std::size_t>(s.joint_count()));
  LocalToModelJob{&s, &goal, Transform::Identity(), model}.run();
  for (IkEffector& e : effectors) e.target = model[static_cast<std::size_t>(e.joint)].translation();
}

int require_limb(const Skeleton& s, std::string_view part, bool left) {
  const int j = find_limb(s, part, left);
  if (j < 0)
    throw std::invalid_argument(std::string("no ") + (left ? "left " : "right ") + std::string(part) +
                                " joint found by name");
  return j;
}

}  // namespace

int find_limb(const Skeleton& skeleton, std::string_view part, bool left) {
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const std::string name = lower(skeleton.joint(j).name);
    if (name.find(part) == std::string::npos || !on_side(name, left)) continue;
    if (name.find("finger") != std::string::npos || name.find("thumb") != std::string::npos ||
        name.find("index") != std::string::npos || name.find("end") != std::string::npos)
      continue;
    return j;
  }
  return -1;
}

IkProblem arm_chain_problem(const Skeleton& skeleton, const ChannelLayout* layout, const Pose& start, int ancestors,
                            std::uint32_t seed) {
  IkProblem p;
  p.start = start;
  p.chain_length = ancestors;
  p.effectors = {{require_limb(skeleton, "hand", true), Eigen::Vector3d::Zero(), 1.0}};
  Pose goal = start;
  std::mt19937 rng(seed);
  perturb(skeleton, layout, p.effectors[0].joint, ancestors, 20.0, rng, goal);
  targets_from(skeleton, goal, p.effectors);
  return p;
}

IkProblem full_body_problem(const Skeleton& skeleton, const ChannelLayout* layout, const Pose& start,
                            std::uint32_t seed) {
  IkProblem p;
  p.start = start;
  p.chain_length = 0;
  p.solve_root_translation = true;
  for (const char* part : {"hand", "foot"})
    for (bool left : {true, false})
      p.effectors.push_back({require_limb(skeleton, part, left), Eigen::Vector3d::Zero(), 1.0});
  Pose goal = start;
  std::mt19937 rng(seed);
  for (const IkEffector& e : p.effectors) perturb(skeleton, layout, e.joint, 0, 10.0, rng, goal);
  targets_from(skeleton, goal, p.effectors);
  return p;
}

IkSolveJob ik_problem_job(const Skeleton& skeleton, const ChannelLayout* layout, const IkProblem& problem,
                          double tolerance, IkWorkspace& workspace, Pose& out) {
  IkSolveJob job;
  job.skeleton = &skeleton;
  job.layout = layout;
  job.start = &problem.start;
  job.effectors = problem.effectors;
  job.chain_length = problem.chain_length;
  job.options.solve_root_translation = problem.solve_root_translation;
  job.options.tolerance = tolerance;
  job.options.max_iterations = 1000;
  job.workspace = &workspace;
  job.output = &out;
  return job;
}

}  // namespace marionette
