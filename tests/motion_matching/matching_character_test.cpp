// A character driven by motion matching on the tour of matching_run.hpp: deterministic, the same with either
// search, and as good as the issue asks on the database of the three Bandai folders, mirrored, at 60 fps (the
// figures are printed: `motion_matching_test --gtest_filter='*Tour*'`).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "bandai.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/motion_matching/matching_run.hpp"
#include "support/sanitizer.hpp"

namespace marionette {
namespace {

bool same_poses(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t f = 0; f < a.size(); ++f)
    for (int j = 0; j < a[f].joint_count(); ++j)
      if (std::memcmp(a[f].rotations[j].coeffs().data(), b[f].rotations[j].coeffs().data(), 4 * sizeof(double)) ||
          std::memcmp(a[f].translations[j].data(), b[f].translations[j].data(), 3 * sizeof(double)))
        return false;
  return true;
}

TEST(MatchingCharacter, BuiltinWalkIsDeterministicAndSearchesAgree) {
  const Character c = builtin_character();
  const DatabaseClip clip{"walk", &c.skeleton, &c.clips.front()};
  const MotionDatabase db = build_motion_database(std::span(&clip, 1), {.fps = 30.0, .mirror = true});
  const MatchingDatabase matching = prepare_matching_database(db, {});
  const std::vector<MatchingInput> inputs = tour_inputs(30.0, 1);
  MatchingOptions boxes, brute;
  brute.search = SearchMethod::BruteForce;
  const MatchingRun a = run_matching(matching, boxes, inputs, 30.0);
  const MatchingRun b = run_matching(matching, boxes, inputs, 30.0);
  const MatchingRun c2 = run_matching(matching, brute, inputs, 30.0);
  EXPECT_TRUE(same_poses(a.poses, b.poses));
  EXPECT_TRUE(same_poses(a.poses, c2.poses));
  EXPECT_EQ(a.report.transitions, c2.report.transitions);
  EXPECT_GT(a.report.searches, static_cast<int>(inputs.size()) / 4);  // every 0.1 s at 30 fps, and more
  for (const Pose& pose : a.poses)
    for (int j = 0; j < pose.joint_count(); ++j) ASSERT_TRUE(pose.translations[j].allFinite());
}

TEST(MatchingCharacter, InvalidUpdatesChangeNothing) {
  const Character c = builtin_character();
  const DatabaseClip clip{"walk", &c.skeleton, &c.clips.front()};
  const MotionDatabase db = build_motion_database(std::span(&clip, 1), {.fps = 30.0, .mirror = false});
  const MatchingDatabase matching = prepare_matching_database(db, {});
  const MatchingOptions options;
  MatchingState state = start_matching(matching, Eigen::Vector3d::Zero(), 0.0);
  MatchingOutput output;
  MatchingInput bad;
  bad.stick = {NAN, 0.0};
  EXPECT_FALSE((MatchingUpdateJob{&matching, &options, bad, 1.0 / 30.0, &state, &output}.run()));
  EXPECT_FALSE((MatchingUpdateJob{&matching, &options, {}, -1.0, &state, &output}.run()));
  EXPECT_FALSE((MatchingUpdateJob{&matching, nullptr, {}, 1.0 / 30.0, &state, &output}.run()));
  EXPECT_EQ(state.searches, 0);
  EXPECT_TRUE((MatchingUpdateJob{&matching, &options, {}, 1.0 / 30.0, &state, &output}.run()));
  EXPECT_EQ(output.pose.joint_count(), c.skeleton.joint_count());
}

TEST(MatchingCharacter, TourOnTheBandaiDatabase) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  if (testing::kAddressSanitizer) GTEST_SKIP() << "the whole database takes minutes under AddressSanitizer";
  std::vector<std::string> files;
  for (const char* folder : {"bandai-locomotion", "bandai-styles", "bandai-standing"})
    for (const auto& entry : std::filesystem::directory_iterator(testing::shared_data(std::string("bvh/") + folder)))
      files.push_back(std::string(folder) + "/" + entry.path().filename().string());
  std::sort(files.begin(), files.end());
  const testing::BandaiClips clips = testing::load_bandai(files);
  const MotionDatabase db = build_motion_database(clips.clips, {.fps = 60.0, .mirror = true});
  EXPECT_GT(db.frame_count(), 170'000);
  const MatchingDatabase matching = prepare_matching_database(db, {});
  const std::vector<MatchingInput> inputs = tour_inputs(60.0, static_cast<int>(db.styles.size()));
  const MatchingRun run = run_matching(matching, {}, inputs, 60.0);
  const MatchingReport& r = run.report;
  std::printf("tour: %d frames, %d searches, %d transitions, search median %.1f us p99 %.1f us\n", r.frames, r.searches,
              r.transitions, r.search_median_microseconds, r.search_p99_microseconds);
  std::printf("foot sliding %.2f cm/s locked, %.2f unlocked; heading error median %.1f deg over %zu changes\n",
              r.foot_sliding_cm_per_s, r.foot_sliding_unlocked_cm_per_s, r.heading_error_median_degrees,
              r.heading_errors_degrees.size());
  for (double e : r.heading_errors_degrees) std::printf("  heading %.1f deg off the stick 1 s after a change\n", e);
  for (const MatchingReport::GaitSpeed& s : r.speeds)
    std::printf("  %s: %.1f of %.1f cm/s (%.0f%%)\n", std::string(gait_name(s.gait)).c_str(), s.reached, s.expected,
                100.0 * s.reached / s.expected);
  for (double s : r.stop_seconds) std::printf("  stopped in %.2f s\n", s);
  std::printf("largest joint change %.1f deg a frame (database p99.9 %.1f), %d pops\n", r.largest_joint_change_degrees,
              r.database_p999_degrees, r.pops);

  EXPECT_LE(r.foot_sliding_cm_per_s, 1.0);
  EXPECT_LE(r.heading_error_median_degrees, 15.0);
  for (const MatchingReport::GaitSpeed& s : r.speeds) {
    EXPECT_GE(s.reached, 0.8 * s.expected) << gait_name(s.gait);
    EXPECT_LE(s.reached, 1.2 * s.expected) << gait_name(s.gait);
  }
  for (double s : r.stop_seconds) {
    EXPECT_GE(s, 0.0);
    EXPECT_LE(s, 1.5);
  }
  EXPECT_EQ(r.pops, 0);

  // Strafing with the facing held at +z: stepping back keeps it; stepping left (Bandai's side steps walk
  // towards the side) turns the body as the side steps do, and goes the stick's way.
  MatchingState state = start_matching(matching, Eigen::Vector3d::Zero(), 0.0);
  MatchingOutput output;
  const MatchingOptions options;
  const auto strafe = [&](Eigen::Vector2d stick, double seconds) {
    MatchingInput in;
    in.stick = stick;
    in.strafe = true;
    in.strafe_facing = 0.0;
    Eigen::Vector3d from = state.root_position;
    for (int f = 0; f < static_cast<int>(seconds * 60.0); ++f) {
      if (f == static_cast<int>((seconds - 1.0) * 60.0)) from = state.root_position;
      ASSERT_TRUE((MatchingUpdateJob{&matching, &options, in, 1.0 / 60.0, &state, &output}.run()));
    }
    const Eigen::Vector3d moved = state.root_position - from;
    EXPECT_LT(std::abs(wrapped_angle(std::atan2(moved.x(), moved.z()) - std::atan2(stick.x(), stick.y()))),
              20.0 * kDegreesToRadians);
  };
  strafe({0.0, -1.0}, 3.0);
  EXPECT_LT(std::abs(state.root_facing), 25.0 * kDegreesToRadians);
  strafe({1.0, 0.0}, 3.0);
  const double side_facing = 0.5 * kPi - matching.motion(Gait::SideLeft, 0).direction;
  EXPECT_GT(side_facing, 45.0 * kDegreesToRadians);  // the side steps face the way they go, more or less
  EXPECT_LT(std::abs(wrapped_angle(state.root_facing - side_facing)), 25.0 * kDegreesToRadians);
}

}  // namespace
}  // namespace marionette
