// The figures on real data: priors learned on Bandai styled clips, scored on a held-out clip of each
// style (walk_002, never in training).
#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "marionette/character/character.hpp"
#include "marionette/ik/effector_tracking.hpp"
#include "marionette/pose_prior/learn_pose_prior.hpp"
#include "marionette/pose_prior/style_prior.hpp"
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

// Missing markers: the held-out clip's hips, head, hands and feet, the whole body solved; the MPJPE in cm.
double missing_markers_error(const Style& style_clips, const PosePrior* prior, int frames) {
  const Character& clip = style_clips.held_out;
  const HumanoidReference& reference = style_clips.reference;
  const Skeleton& s = clip.skeleton;
  std::vector<Pose> truth = clip_poses(s, clip.clips.front(), 30.0);
  truth.resize(std::min<std::size_t>(truth.size(), static_cast<std::size_t>(frames)));
  std::unique_ptr<StylePrior> style;
  if (prior != nullptr) {
    const WeightedPosePrior parts[] = {{prior, 1.0}};
    style = std::make_unique<StylePrior>(s, reference.pose, &reference.detection.map, parts);
  }
  // The first frame starts from the training reference pose.
  const Pose& start = reference.pose;
  const std::vector<int> joints = markers(s);
  std::vector<Pose> solved;
  EffectorTrackingJob job;
  job.skeleton = &s;
  job.layout = clip.layout();
  job.reference = truth;
  job.markers = joints;
  job.start = &start;
  job.prior = style.get();
  job.output = &solved;
  EXPECT_TRUE(job.run());
  // The body's joints: joint_Root is a ground marker that follows the hips wherever the solve puts it.
  return mean_joint_position_error(s, solved, truth, joint_subtree(s, *s.find("Hips")));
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

}  // namespace
}  // namespace marionette
