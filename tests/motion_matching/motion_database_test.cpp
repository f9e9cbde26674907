// Databases built from real clips: frames, ranges, tags, contacts, the ground frame and the features.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "bandai.hpp"
#include "marionette/animation/bake.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

TEST(MotionTags, FromClipNames) {
  EXPECT_EQ(tags_from_name("dataset-1_walk-back_old_002").gait, Gait::Back);
  EXPECT_EQ(tags_from_name("dataset-1_walk-back_old_002").style, "old");
  EXPECT_EQ(tags_from_name("dataset-2_walk-turn-left_normal_001").gait, Gait::Walk);
  EXPECT_EQ(tags_from_name("dataset-1_walk-left_sad_001").gait, Gait::SideLeft);
  EXPECT_EQ(tags_from_name("dataset-1_walk-right_sad_001").gait, Gait::SideRight);
  EXPECT_EQ(tags_from_name("dataset-1_dash_giant_001").gait, Gait::Dash);
  EXPECT_EQ(tags_from_name("dataset-1_dash_giant_001").style, "giant");
  EXPECT_EQ(tags_from_name("dataset-2_run_normal_010").gait, Gait::Run);
  EXPECT_EQ(tags_from_name("Run_042").style, "normal");  // a take number is no style
  EXPECT_FALSE(tags_from_name("dataset-1_bow_normal_001").gait.has_value());
  EXPECT_FALSE(tags_from_name("01_01").gait.has_value());
}

TEST(FeatureWeights, ParsedByGroupNameWithTheRestKept) {
  const FeatureWeights w = parse_feature_weights("trajectory_direction=2, foot_position=0");
  EXPECT_EQ(w[FeatureGroup::TrajectoryDirection], 2.0);
  EXPECT_EQ(w[FeatureGroup::FootPosition], 0.0);
  EXPECT_EQ(w[FeatureGroup::FootVelocity], FeatureWeights{}[FeatureGroup::FootVelocity]);
  EXPECT_EQ(format_feature_weights(w),
            "foot_position=0,foot_velocity=1,hips_velocity=1,trajectory_position=1,trajectory_direction=2");
  EXPECT_EQ(parse_feature_weights(format_feature_weights(w)).weights, w.weights);
  const auto message = [](std::string_view text) {
    try {
      parse_feature_weights(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(""),
            "expected GROUP=VALUE with GROUP one of foot_position, foot_velocity, hips_velocity, "
            "trajectory_position, trajectory_direction, found \"\"");
  EXPECT_NE(message("foot_position=1,").find("found \"\""), std::string::npos);
  EXPECT_NE(message("foot_position").find("found \"foot_position\""), std::string::npos);
  EXPECT_EQ(message("hips_velocity=nan"), "hips_velocity: expected a weight from 0 to 100, found \"nan\"");
  EXPECT_EQ(message("hips_velocity=101"), "hips_velocity: expected a weight from 0 to 100, found \"101\"");
  EXPECT_EQ(message("hips_velocity=1,hips_velocity=1"), "expected each group once, found hips_velocity twice");
  EXPECT_EQ(message("foot_position=0,foot_velocity=0,hips_velocity=0,trajectory_position=0,trajectory_direction=0"),
            "expected a weight above 0, found all 5 at 0");
}

TEST(MotionDatabase, BuiltinWalkWithoutSharedData) {
  const Character c = builtin_character();
  const DatabaseClip clip{"walk", &c.skeleton, &c.clips.front()};
  const MotionDatabase db = build_motion_database(std::span(&clip, 1), {.fps = 30.0, .mirror = false});
  ASSERT_EQ(db.ranges.size(), 1u);
  EXPECT_EQ(db.frame_count(), baked_frame_count(c.clips.front().duration(), 30.0));
  EXPECT_EQ(db.ranges[0].gait, Gait::Walk);
  EXPECT_EQ(db.raw_features.size(), static_cast<std::size_t>(db.frame_count()) * kFeatureCount);
  // A group's weight scales its normalised features and nothing else.
  FeatureWeights heavier;
  heavier[FeatureGroup::HipsVelocity] *= 4.0;
  const std::vector<float> plain = normalized_features(db, {}), weighted = normalized_features(db, heavier);
  const int hips = feature_group_begin(FeatureGroup::HipsVelocity);
  for (std::size_t i = 0; i < plain.size(); ++i) {
    const int k = static_cast<int>(i % kFeatureCount);
    if (k >= hips && k < hips + feature_group_size(FeatureGroup::HipsVelocity))
      EXPECT_FLOAT_EQ(weighted[i], 4.0f * plain[i]);
    else
      EXPECT_EQ(weighted[i], plain[i]);
  }
}

class BandaiDatabase : public ::testing::Test {
 protected:
  void SetUp() override {
    MARIONETTE_REQUIRE_SHARED_DATA();
    if (!clips) {
      clips = new testing::BandaiClips(testing::load_bandai(testing::kBandaiSample));
      int reported = 0;
      db = new MotionDatabase(
          build_motion_database(clips->clips, {.fps = 60.0, .mirror = true}, [&](int done, int) { reported = done; }));
      progress_reported = reported;
    }
  }
  static inline testing::BandaiClips* clips = nullptr;
  static inline MotionDatabase* db = nullptr;
  static inline int progress_reported = 0;
};

TEST_F(BandaiDatabase, RangesCoverEveryFrameOfEveryClipAndItsMirror) {
  ASSERT_EQ(db->ranges.size(), 2 * clips->clips.size());
  EXPECT_EQ(progress_reported, static_cast<int>(clips->clips.size()));
  int begin = 0;
  for (std::size_t i = 0; i < db->ranges.size(); ++i) {
    const MotionRange& r = db->ranges[i];
    const Clip& clip = *clips->clips[i / 2].clip;
    EXPECT_EQ(r.begin, begin);
    EXPECT_EQ(r.end - r.begin, baked_frame_count(clip.duration(), 60.0)) << r.name;
    EXPECT_EQ(r.mirrored, i % 2 == 1);
    begin = r.end;
  }
  EXPECT_EQ(begin, db->frame_count());
  EXPECT_EQ(db->joint_count(), 22);
  EXPECT_EQ(db->rotations.size(), static_cast<std::size_t>(db->frame_count()) * 22);
  EXPECT_EQ(db->cm_per_unit, 1.0);  // Bandai is in centimetres
  EXPECT_NEAR(db->leg_length, 80.0, 10.0);
}

TEST_F(BandaiDatabase, TagsFromNamesAndMirroring) {
  EXPECT_EQ(db->ranges[0].gait, Gait::Walk);
  EXPECT_EQ(db->ranges[2].gait, Gait::Run);
  EXPECT_EQ(db->ranges[6].gait, Gait::SideLeft);
  EXPECT_EQ(db->ranges[7].gait, Gait::SideRight);  // the mirror image of a step to the left
  EXPECT_EQ(db->ranges[8].gait, Gait::Back);
  EXPECT_EQ(db->ranges[10].gait, Gait::Stand);  // "bow": no gait word, and it hardly moves
  EXPECT_EQ(db->styles[db->ranges[6].style], "old");
  for (const MotionRange& r : db->ranges)
    for (int f = r.begin; f < r.end; ++f) ASSERT_EQ(db->tags[f], gait_bit(r.gait) | style_tag(r.style));
}

TEST_F(BandaiDatabase, WalkingFeetTouchTheGroundAboutHalfTheTime) {
  for (const int r : {0, 1}) {
    const MotionRange& walk = db->ranges[r];
    std::array<int, 2> on{};
    for (int f = walk.begin; f < walk.end; ++f)
      for (int side = 0; side < 2; ++side) on[side] += db->contacts[f] >> side & 1;
    for (int side = 0; side < 2; ++side) {
      const double share = static_cast<double>(on[side]) / (walk.end - walk.begin);
      EXPECT_GT(share, 0.35) << walk.name << " side " << side;
      EXPECT_LT(share, 0.85) << walk.name << " side " << side;
    }
  }
}

TEST_F(BandaiDatabase, FramesInTheGroundFrameReproduceTheClip) {
  // A database frame placed on its own ground frame is the clip's pose at that time.
  const Character& c = clips->characters[0];
  const ClipPlayer player(c.skeleton, c.clips.front());
  Pose clip_pose(c.skeleton.joint_count()), frame_pose;
  std::vector<Transform> expected(22), actual(22);
  for (const int f : {0, 17, 60, 101}) {
    player.sample(f / 60.0, WrapMode::Clamp, clip_pose);
    database_pose(*db, f, frame_pose);
    const Transform ground(Eigen::Translation3d(db->root_positions[f].cast<double>()) *
                           db->root_facings[f].cast<double>());
    for (int j : c.skeleton.roots()) {
      frame_pose.rotations[j] = Eigen::Quaterniond(ground.rotation()) * frame_pose.rotations[j];
      frame_pose.translations[j] = ground * frame_pose.translations[j];
    }
    LocalToModelJob{&c.skeleton, &clip_pose, Transform::Identity(), expected}.run();
    LocalToModelJob{&c.skeleton, &frame_pose, Transform::Identity(), actual}.run();
    for (int j = 1; j < 22; ++j)  // joint 0, joint_Root above the hips, stays at rest in the database
      EXPECT_LT((expected[j].translation() - actual[j].translation()).norm(), 1e-3) << "frame " << f << " joint " << j;
    EXPECT_NEAR(db->root_positions[f].y(), 0.0f, 1e-6f);
  }
}

TEST_F(BandaiDatabase, TrajectoryFeaturesPointWhereTheClipGoes) {
  // Walking forward: the point 1 s ahead is straight ahead, about a walk's speed away; the facing holds.
  const MotionRange& walk = db->ranges[0];
  const int f = walk.begin + 30;
  const float* x = &db->raw_features[static_cast<std::size_t>(f) * kFeatureCount];
  const int p = feature_group_begin(FeatureGroup::TrajectoryPosition),
            d = feature_group_begin(FeatureGroup::TrajectoryDirection);
  const double speed = db->gait_motions()[0][static_cast<int>(Gait::Walk)].speed;
  EXPECT_GT(speed, 80.0);  // cm/s
  EXPECT_LT(speed, 200.0);
  EXPECT_GT(x[p + 5], 0.6 * speed);             // forward (z) at 1 s
  EXPECT_LT(std::abs(x[p + 4]), 0.25 * speed);  // little sideways
  EXPECT_GT(x[d + 5], 0.9f);                    // still facing forward
  // Stepping back: the future lies behind.
  const MotionRange& back = db->ranges[8];
  EXPECT_LT(db->raw_features[static_cast<std::size_t>(back.begin + 40) * kFeatureCount + p + 5], 0.0f);
  // Feature deviations are positive and the database's features finite.
  for (float v : db->feature_deviation) EXPECT_GT(v, 0.0f);
  for (float v : db->raw_features) ASSERT_TRUE(std::isfinite(v));
}

TEST_F(BandaiDatabase, GaitsMoveTheWayTheirNamesSay) {
  // Walks go ahead, back steps back; Bandai's side steps walk towards their side with the body turned most
  // of the way there, and the mirror's the other way.
  const std::array<GaitMotion, kGaitCount> m = db->gait_motions()[0];
  EXPECT_LT(std::abs(m[static_cast<int>(Gait::Walk)].direction), 10.0 * kDegreesToRadians);
  EXPECT_GT(std::abs(m[static_cast<int>(Gait::Back)].direction), 160.0 * kDegreesToRadians);
  const double left = m[static_cast<int>(Gait::SideLeft)].direction,
               right = m[static_cast<int>(Gait::SideRight)].direction;
  EXPECT_GT(left, 0.0);
  EXPECT_LT(left, 45.0 * kDegreesToRadians);
  EXPECT_NEAR(right, -left, 1e-6);
  EXPECT_GT(m[static_cast<int>(Gait::SideLeft)].speed, 0.5 * m[static_cast<int>(Gait::Walk)].speed);
}

TEST_F(BandaiDatabase, TurnLeftMirrorsToTurnRight) {
  // The walk turning left, mirrored, turns right: the facing 1 s ahead is to the other side.
  const MotionRange& left = db->ranges[4];
  const MotionRange& right = db->ranges[5];
  const int d = feature_group_begin(FeatureGroup::TrajectoryDirection);
  double turn_left = 0.0, turn_right = 0.0;
  for (int f = 0; f < left.end - left.begin; ++f) {
    turn_left += db->raw_features[static_cast<std::size_t>(left.begin + f) * kFeatureCount + d + 4];
    turn_right += db->raw_features[static_cast<std::size_t>(right.begin + f) * kFeatureCount + d + 4];
  }
  EXPECT_GT(turn_left, 0.0);  // +x is the character's left
  EXPECT_NEAR(turn_right, -turn_left, 1e-3 * std::abs(turn_left));
}

TEST(MotionDatabase, RefusesSkeletonsThatAreNotHumanoid) {
  Skeleton s;
  Joint a, b;
  a.name = "a";
  b.name = "b";
  b.parent = 0;
  b.offset = {0, 1, 0};
  s.add_joint(a);
  s.add_joint(b);
  ChannelClip motion;
  const Clip clip{motion};
  const DatabaseClip c{"x", &s, &clip};
  try {
    build_motion_database(std::span(&c, 1), {.fps = 60.0, .mirror = false});
    FAIL() << "built a database on a two-joint skeleton";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected a humanoid skeleton"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace marionette
