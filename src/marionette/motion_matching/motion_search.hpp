#pragma once
// Finding the database frame whose features are nearest a query (the sum of squared differences of the
// normalised features, motion_database.hpp), among the frames whose tags match.
//
// Two searches that return the same frame and cost, bit for bit:
//  - BruteForce: every frame, sixteen at a time by the SIMD kernel (Highway, the target in force);
//  - Boxes: Holden's bounding boxes, two levels of them. The features' smallest and largest values over
//    boxes of 16 and of 256 frames give a lower bound of the cost of every frame inside. The large boxes'
//    bounds are computed at once (SIMD, sixteen boxes at a time) and the boxes visited nearest first, so that
//    the best cost falls fast; a visited large box's sixteen small boxes get their bounds at once too, and
//    the frames of those that could hold a better frame are costed by the brute force's kernel. A box whose
//    tags cannot match the query is never looked at.
// Ties go to the lower frame index, so both agree on equal costs too.
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "marionette/motion_matching/motion_database.hpp"

namespace marionette {

inline constexpr int kSearchBlock = 16;  // frames costed together, frames in a small box, small boxes in a large one
inline constexpr int kSearchLargeBox = kSearchBlock * kSearchBlock;  // frames in a large box
// Boxes in groups of kSearchBlock, laid out like a block of frames: kFeatureCount rows of the boxes' smallest
// values, then kFeatureCount rows of their largest.
inline constexpr int kBoxBlockFloats = 2 * kFeatureCount * kSearchBlock;

struct MotionSearchIndex {
  int frame_count = 0;
  // Per block of kSearchBlock frames: kFeatureCount rows of kSearchBlock values (feature-major), the last
  // block padded with frames that never match.
  std::vector<float> blocks;
  // Per frame: its tags (MotionDatabase::tags) and, at bit kContactTagShift + its contact bits, its contact
  // state; or 0 where it may not be matched (the last frames of each range, whose future runs past the clip's
  // end; padding).
  std::vector<std::uint64_t> tags;
  // Per large box, its small boxes (kBoxBlockFloats); per kSearchBlock large boxes, theirs. A box's smallest
  // value is +infinity and its largest -infinity where it holds no frame that may match. And per box, the
  // union of the tags of its frames.
  std::vector<float> small_blocks, large_blocks;
  std::vector<std::uint64_t> small_tags, large_tags;
};
inline constexpr int kContactTagShift = 32;

// Frames this close to the end of their range are never matched (seconds): playing on from them would run
// into the clip's end at once.
inline constexpr double kRangeEndMargin = 0.2;

// `features`: kFeatureCount normalised features per frame (normalized_features).
MotionSearchIndex build_search_index(const MotionDatabase& db, std::span<const float> features);

struct MotionQuery {
  std::array<float, kFeatureCount> features{};  // normalised like the database's
  // A frame matches when its tags share a bit with each mask.
  std::uint32_t gaits = kAllGaits;
  std::uint32_t styles = ~0u << kGaitCount;
  // Bit s: frames whose contact bits (MotionDatabase::contacts) are s match. The playing frame's state alone
  // keeps the feet that are down down across a transition.
  std::uint8_t contact_states = 0xF;
  // Frames [exclude_begin, exclude_end) are skipped (the neighbourhood of the frame playing).
  int exclude_begin = 0, exclude_end = 0;
  // Only frames that cost less are returned (the cost of playing on, say); infinity for any.
  float cost_to_beat = INFINITY;
};

struct MotionSearchResult {
  int frame = -1;  // -1 when no matching frame costs less than cost_to_beat
  float cost = INFINITY;
  int frames_costed = 0;  // work done: frames whose cost was computed
};

enum class SearchMethod { BruteForce, Boxes };

struct MotionSearchJob {
  const MotionSearchIndex* index = nullptr;
  MotionQuery query;
  SearchMethod method = SearchMethod::Boxes;
  MotionSearchResult* result = nullptr;

  bool validate() const;
  // Returns false, writing nothing, when validate() fails.
  bool run() const;
};

// The kernel both searches use: the costs of the kSearchBlock frames of `block` (feature-major) against
// `query` (kFeatureCount values), summed feature by feature in order (no fused multiply-add).
void block_costs(const float* block, const float* query, float* costs);
// The lower bounds of the kSearchBlock boxes of a group (kBoxBlockFloats, MotionSearchIndex's layout): the
// squared distances from the query to the boxes, summed feature by feature in order like the costs.
void box_block_bounds(const float* boxes, const float* query, float* bounds);

}  // namespace marionette
