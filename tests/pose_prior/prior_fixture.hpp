#pragma once
// The built-in character with its humanoid map, random poses around its walk, and priors learned on the walk.
#include <random>
#include <vector>

#include "marionette/character/builtin.hpp"
#include "marionette/pose_prior/learn_pose_prior.hpp"
#include "marionette/pose_prior/pose_features.hpp"
#include "marionette/retarget/humanoid_map.hpp"

namespace marionette::testing {

struct BuiltinPrior {
  Character character = builtin_character();
  Pose reference = rest_pose(character.skeleton);
  HumanoidMap map = detect_humanoid_map(character.skeleton, reference).map;
  PoseFeatureLayout layout = make_pose_feature_layout(character.skeleton, reference, map);
  PoseFeatureBinding binding = bind_pose_features(layout, character.skeleton, reference, nullptr);
  std::vector<Pose> walk = clip_poses(character.skeleton, character.clips.front(), 30.0);

  Eigen::MatrixXd walk_features() const { return pose_feature_rows(binding, walk); }
  PosePrior learn(PoseModelKind kind, int iterations = 60, GplvmParts parts = GplvmParts::Limbs) const {
    PosePriorOptions options;
    options.kind = kind;
    options.parts = parts;
    options.latent = 2;
    options.active = 40;
    options.iterations = iterations;
    return learn_pose_prior(layout, walk_features(), options);
  }
};

// `pose` with every joint turned by a random rotation of up to `radians`.
inline Pose jitter(const Pose& pose, double radians, std::mt19937& random) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Pose out = pose;
  for (auto& r : out.rotations) {
    const Eigen::Vector3d axis = Eigen::Vector3d(u(random), u(random), u(random)).normalized();
    r = (Eigen::Quaterniond(Eigen::AngleAxisd(radians * u(random), axis)) * r).normalized();
  }
  return out;
}

}  // namespace marionette::testing
