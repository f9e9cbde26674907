// The figures on real data: priors learned on Bandai styled clips, scored on a held-out clip of each
// style (walk_002, never in training).
#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "marionette/character/builtin.hpp"
#include "marionette/character/character.hpp"
#include "marionette/ik/effector_tracking.hpp"
#include "marionette/pose_prior/learn_pose_prior.hpp"
#include "marionette/pose_prior/style_prior.hpp"
#include "marionette/retarget/retarget_clip.hpp"
#include "support/sanitizer.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

const std::vector<std::string> kTrainingMotions = {"dash", "run", "walk-back", "walk-left", "walk-right", "walk"};

struct Style {
  std::vector<Character> training;
  Character held_out;
  HumanoidReference reference;  // the training clips' (their first frame: Bandai's rest pose is not a body's)
};

Style load_style(const std::string& style) {
  Style s;
  const std::filesystem::path folder = testing::shared_data("bvh/bandai-styles");
  for (const std::string& motion : kTrainingMotions)
    s.training.push_back(load_character((folder / ("dataset-1_" + motion + "_" + style + "_001.bvh")).string()));
  s.held_out = load_character((folder / ("dataset-1_walk_" + style + "_002.bvh")).string());
  s.reference = find_humanoid_reference(s.training.front().skeleton, &s.training.front().clips.front(), std::nullopt);
  return s;
}

PosePrior learn(const Style& s, PoseModelKind kind, const std::string& name) {
  std::vector<TrainingClip> clips;
  for (const Character& c : s.training) clips.push_back({c.source, &c.skeleton, &c.clips.front()});
  PosePriorOptions options;
  options.kind = kind;
  options.style = name;
  options.iterations = 100;
  return learn_pose_prior_from_clips(clips, options);
}

std::vector<int> markers(const Skeleton& s) {
  std::vector<int> out;
  for (const char* name : {"Hips", "Head", "Hand_L", "Hand_R", "Foot_L", "Foot_R"}) out.push_back(*s.find(name));
  return out;
}

// Missing markers: the first `frames` of `truth` solved from `markers` alone, from `start`, with `prior` bound
// through `reference`; the MPJPE in cm of the hips and every joint below them.
double tracking_error(const Character& character, std::vector<Pose> truth, const Pose& start,
                      const HumanoidReference& reference, const PosePrior* prior, const std::vector<int>& markers,
                      int frames) {
  const Skeleton& s = character.skeleton;
  truth.resize(std::min<std::size_t>(truth.size(), static_cast<std::size_t>(frames)));
  std::unique_ptr<StylePrior> style;
  if (prior != nullptr) {
    const WeightedPosePrior parts[] = {{prior, 1.0}};
    style = std::make_unique<StylePrior>(s, reference.pose, &reference.detection.map, parts);
  }
  std::vector<Pose> solved;
  EffectorTrackingJob job;
  job.skeleton = &s;
  job.layout = character.layout();
  job.reference = truth;
  job.markers = markers;
  job.start = &start;
  job.prior = style.get();
  job.output = &solved;
  EXPECT_TRUE(job.run());
  return mean_joint_position_error(s, solved, truth,
                                   joint_subtree(s, reference.detection.map.joint(HumanoidRole::Hips)));
}

// The held-out clip's hips, head, hands and feet, the whole body solved from the training reference pose. (The
// body's joints: joint_Root is a ground marker that follows the hips wherever the solve puts it.)
double missing_markers_error(const Style& style_clips, const PosePrior* prior, int frames) {
  const Character& clip = style_clips.held_out;
  return tracking_error(clip, clip_poses(clip.skeleton, clip.clips.front(), 30.0), style_clips.reference.pose,
                        style_clips.reference, prior, markers(clip.skeleton), frames);
}

class BandaiPrior : public ::testing::Test {
 protected:
  void SetUp() override {
    MARIONETTE_REQUIRE_SHARED_DATA();
    if (testing::kAddressSanitizer) GTEST_SKIP() << "learning from real clips takes minutes under AddressSanitizer";
  }
};

TEST_F(BandaiPrior, HeldOutPosesOfItsStyleAreMoreLikely) {
  const Style old_style = load_style("old"), proud = load_style("proud");
  const PosePrior prior = learn(old_style, PoseModelKind::Gplvm, "old");
  const Skeleton& s = old_style.held_out.skeleton;
  const WeightedPosePrior parts[] = {{&prior, 1.0}};
  const StylePrior style(s, old_style.reference.pose, &old_style.reference.detection.map, parts);
  const auto mean_energy = [&](const Character& c) {
    double sum = 0;
    const std::vector<Pose> poses = clip_poses(c.skeleton, c.clips.front(), 30.0);
    Eigen::VectorXd latent;
    for (const Pose& p : poses) {
      style.start_latent(p, latent);
      sum += style.evaluate(p, latent, nullptr, nullptr);
    }
    return sum / static_cast<double>(poses.size());
  };
  EXPECT_LT(mean_energy(old_style.held_out), mean_energy(proud.held_out));
}

TEST_F(BandaiPrior, MissingMarkersErrorFallsByFortyPercent) {
  const Style s = load_style("old");
  const int frames = 120;
  const double without = missing_markers_error(s, nullptr, frames);
  for (PoseModelKind kind : {PoseModelKind::Pca, PoseModelKind::Gplvm}) {
    const PosePrior prior = learn(s, kind, "old");
    const double with = missing_markers_error(s, &prior, frames);
    std::printf("missing markers, old walk_002, %d frames: MPJPE without a prior %.2f cm, with %s %.2f cm\n", frames,
                without, prior.kind(), with);
    EXPECT_LT(with, 0.6 * without) << prior.kind();
  }
}

TEST_F(BandaiPrior, ItsOwnStyleFitsBetterThanAnother) {
  const Style old_style = load_style("old"), proud = load_style("proud");
  const int frames = 90;
  for (PoseModelKind kind : {PoseModelKind::Pca, PoseModelKind::Gplvm}) {
    const PosePrior own = learn(old_style, kind, "old");
    const PosePrior other = learn(proud, kind, "proud");
    EXPECT_LT(missing_markers_error(old_style, &own, frames), missing_markers_error(old_style, &other, frames))
        << own.kind();
  }
}

TEST_F(BandaiPrior, OnTheBuiltInCharacterTheErrorFallsToo) {
  // The priors of the Bandai rig, bound to builtin: through the humanoid maps; the held-out walk retargeted
  // onto it (from its first frame, as `marionette retarget` does) and solved from its markers there.
  const Style s = load_style("normal");
  const Character builtin = builtin_character();
  const HumanoidReference target = find_humanoid_reference(builtin.skeleton, nullptr, std::nullopt);
  const Character& walk = s.held_out;
  const HumanoidReference source = find_humanoid_reference(walk.skeleton, &walk.clips.front(), std::nullopt);
  const RetargetRig rig =
      build_retarget_rig({&walk.skeleton, &source.detection.map, &source.pose, walk.layout()},
                         {&builtin.skeleton, &target.detection.map, &target.pose, builtin.layout()});
  std::vector<Pose> truth;
  for (const PoseKey& key : retarget_clip(rig, walk.clips.front(), {.fps = 30.0, .plant_feet = false}).keys.keys)
    truth.push_back(key.pose);
  std::vector<int> joints;
  for (const char* name : {"Hips", "Head", "LeftHand", "RightHand", "LeftFoot", "RightFoot"})
    joints.push_back(*builtin.skeleton.find(name));
  const int frames = 90;
  const double without = tracking_error(builtin, truth, target.pose, target, nullptr, joints, frames);
  for (PoseModelKind kind : {PoseModelKind::Pca, PoseModelKind::Gplvm}) {
    const PosePrior prior = learn(s, kind, "normal");
    const double with = tracking_error(builtin, truth, target.pose, target, &prior, joints, frames);
    std::printf(
        "missing markers, normal walk_002 on builtin:, %d frames: MPJPE without a prior %.2f cm, with %s %.2f cm\n",
        frames, without, prior.kind(), with);
    EXPECT_LT(with, 0.6 * without) << prior.kind();
  }
}

}  // namespace
}  // namespace marionette
