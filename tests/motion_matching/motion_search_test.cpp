// The bounding-box search returns exactly what the brute force does, which is the least cost found by a plain
// loop; tags, exclusions and the cost to beat are honoured; every SIMD target agrees.
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "bandai.hpp"
#include "marionette/motion_matching/matching_run.hpp"
#include "marionette/motion_matching/motion_search.hpp"
#include "marionette/platform/simd_target.hpp"

namespace marionette {
namespace {

// A database whose features wander smoothly, as real ones do (boxes then prune), in ranges with varied tags.
MotionDatabase synthetic_database(int frames, unsigned seed) {
  MotionDatabase db;
  db.fps = 60.0;
  db.styles = {"normal", "old"};
  std::mt19937 random(seed);
  std::normal_distribution<float> step(0.0f, 0.1f);
  std::array<float, kFeatureCount> x{};
  for (int begin = 0; begin < frames;) {
    const int end = std::min(frames, begin + 50 + static_cast<int>(random() % 200));
    MotionRange r{.name = "r",
                  .begin = begin,
                  .end = end,
                  .gait = static_cast<Gait>(random() % kGaitCount),
                  .style = static_cast<int>(random() % 2),
                  .mirrored = false};
    for (int f = begin; f < end; ++f) {
      for (float& v : x) v += step(random);
      db.raw_features.insert(db.raw_features.end(), x.begin(), x.end());
      db.tags.push_back(gait_bit(r.gait) | style_tag(r.style));
      db.contacts.push_back(static_cast<std::uint8_t>(random() % 4));
      db.root_positions.emplace_back(0.0f, 0.0f, 0.0f);
    }
    db.ranges.push_back(r);
    begin = end;
  }
  db.feature_deviation.fill(1.0f);
  return db;
}

MotionSearchResult search(const MotionSearchIndex& index, const MotionQuery& q, SearchMethod method) {
  MotionSearchResult result;
  EXPECT_TRUE((MotionSearchJob{&index, q, method, &result}.run()));
  return result;
}

// The plain loop: every frame, the float sum in feature order.
int plain_search(const MotionSearchIndex& index, std::span<const float> features, const MotionQuery& q) {
  int best = -1;
  float best_cost = q.cost_to_beat;
  for (int f = 0; f < index.frame_count; ++f) {
    if (!(index.tags[f] & q.gaits) || !(index.tags[f] & q.styles) ||
        !(index.tags[f] >> kContactTagShift & q.contact_states) || (f >= q.exclude_begin && f < q.exclude_end))
      continue;
    float cost = 0.0f;
    for (int k = 0; k < kFeatureCount; ++k) {
      const float d = features[static_cast<std::size_t>(f) * kFeatureCount + k] - q.features[k];
      cost += d * d;
    }
    if (cost < best_cost) best_cost = cost, best = f;
  }
  return best;
}

void expect_searches_agree(const MotionDatabase& db, std::span<const float> features, int queries, unsigned seed) {
  const MotionSearchIndex index = build_search_index(db, features);
  std::mt19937 random(seed);
  std::normal_distribution<float> noise(0.0f, 0.3f);
  int pruned = 0;
  for (int i = 0; i < queries; ++i) {
    const int near = static_cast<int>(random() % db.frame_count());
    MotionQuery q;
    for (int k = 0; k < kFeatureCount; ++k)
      q.features[k] = features[static_cast<std::size_t>(near) * kFeatureCount + k] + noise(random);
    if (i % 3 == 1) q.gaits = gait_bit(static_cast<Gait>(random() % kGaitCount)) | gait_bit(Gait::Walk);
    if (i % 4 == 2) q.styles = style_tag(1);
    if (i % 2 == 0) q.exclude_begin = near - 12, q.exclude_end = near + 13;
    if (i % 5 == 3) q.cost_to_beat = 0.5f;
    if (i % 7 == 4) q.contact_states = static_cast<std::uint8_t>(1u << (random() % 4));
    const MotionSearchResult brute = search(index, q, SearchMethod::BruteForce);
    const MotionSearchResult boxes = search(index, q, SearchMethod::Boxes);
    ASSERT_EQ(boxes.frame, brute.frame) << "query " << i;
    ASSERT_EQ(std::memcmp(&boxes.cost, &brute.cost, sizeof(float)), 0) << "query " << i;
    ASSERT_EQ(brute.frame, plain_search(index, features, q)) << "query " << i;
    if (brute.frame >= 0) {
      EXPECT_TRUE(index.tags[brute.frame] & q.gaits);
      EXPECT_TRUE(index.tags[brute.frame] & q.styles);
      EXPECT_TRUE(q.contact_states >> db.contacts[brute.frame] & 1);
      EXPECT_TRUE(brute.frame < q.exclude_begin || brute.frame >= q.exclude_end);
      EXPECT_LT(brute.cost, q.cost_to_beat);
    }
    pruned += boxes.frames_costed < brute.frames_costed / 2;
  }
  EXPECT_GT(pruned, queries / 2) << "the boxes should skip most frames of most queries";
}

TEST(MotionSearch, BoxesEqualBruteForceOnSyntheticFeatures) {
  const MotionDatabase db = synthetic_database(20'000, 7);
  expect_searches_agree(db, db.raw_features, 400, 11);
}

TEST(MotionSearch, EveryTargetFindsTheSameFrame) {
  const MotionDatabase db = synthetic_database(5'000, 3);
  const SimdTarget before = simd_target();
  for (SimdTarget target : supported_simd_targets()) {
    set_simd_target(target);
    expect_searches_agree(db, db.raw_features, 100, 5);
  }
  set_simd_target(before);
}

TEST(MotionSearch, ClipEndsAreNeverMatched) {
  const MotionDatabase db = synthetic_database(3'000, 9);
  const MotionSearchIndex index = build_search_index(db, db.raw_features);
  const int margin = static_cast<int>(std::lround(kRangeEndMargin * db.fps));
  for (const MotionRange& r : db.ranges) {
    EXPECT_NE(index.tags[r.end - margin - 1], 0u);
    for (int f = r.end - margin; f < r.end; ++f) EXPECT_EQ(index.tags[f], 0u);
    EXPECT_EQ(index.tags[r.begin] >> kContactTagShift, 1u << db.contacts[r.begin]);
  }
  // Asking for the features of a clip's last frame finds another.
  const MotionRange& r = db.ranges[1];
  MotionQuery q;
  std::copy_n(&db.raw_features[static_cast<std::size_t>(r.end - 1) * kFeatureCount], kFeatureCount, q.features.begin());
  const MotionSearchResult found = search(index, q, SearchMethod::Boxes);
  EXPECT_TRUE(found.frame < r.end - margin || found.frame >= r.end);
}

TEST(MotionSearch, InvalidJobsWriteNothing) {
  const MotionDatabase db = synthetic_database(100, 1);
  const MotionSearchIndex index = build_search_index(db, db.raw_features);
  MotionSearchResult result;
  result.frame = 42;
  MotionQuery q;
  q.cost_to_beat = NAN;
  EXPECT_FALSE((MotionSearchJob{&index, q, SearchMethod::Boxes, &result}.run()));
  EXPECT_FALSE((MotionSearchJob{nullptr, q, SearchMethod::Boxes, &result}.run()));
  EXPECT_EQ(result.frame, 42);
}

TEST(MotionSearch, TheControllersQueriesFindTheSameFrameByBoth) {
  // The queries the controller makes on the tour (searching at every frame): standing, starts, turns, style
  // changes and strafing, with their real tags, contacts, exclusions and costs to beat.
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::BandaiClips clips = testing::load_bandai(testing::kBandaiSample);
  const MotionDatabase db = build_motion_database(clips.clips, {.fps = 60.0, .mirror = true});
  const MatchingDatabase matching = prepare_matching_database(db, {});
  int found = 0;
  for (const MotionQuery& q : recorded_queries(matching, tour_inputs(60.0, static_cast<int>(db.styles.size())), 60.0)) {
    const MotionSearchResult brute = search(matching.index, q, SearchMethod::BruteForce);
    const MotionSearchResult boxes = search(matching.index, q, SearchMethod::Boxes);
    ASSERT_EQ(boxes.frame, brute.frame);
    ASSERT_EQ(std::memcmp(&boxes.cost, &brute.cost, sizeof(float)), 0);
    ASSERT_EQ(brute.frame, plain_search(matching.index, matching.features, q));
    found += brute.frame >= 0;
  }
  EXPECT_GT(found, 100);
}

TEST(MotionSearch, BandaiFeaturesBoxesEqualBruteForce) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const testing::BandaiClips clips = testing::load_bandai(testing::kBandaiSample);
  const MotionDatabase db = build_motion_database(clips.clips, {.fps = 60.0, .mirror = true});
  const std::vector<float> features = normalized_features(db, {});
  expect_searches_agree(db, features, 300, 13);
}

}  // namespace
}  // namespace marionette
