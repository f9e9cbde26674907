#include "marionette/motion_matching/motion_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "marionette/platform/simd_target.hpp"

namespace marionette {
namespace {

bool matches(std::uint64_t tag, const MotionQuery& q) {
  return (tag & q.gaits) != 0 && (tag & q.styles) != 0 && (tag >> kContactTagShift & q.contact_states) != 0;
}

struct Best {
  int frame = -1;
  float cost = INFINITY;
  int costed = 0;
  // Pruning allows for a bound a rounding above its box's true least cost.
  float prune_limit() const { return cost * (1.0f + 1e-6f); }
};

void cost_block(const MotionSearchIndex& index, const MotionQuery& q, int block, Best& best) {
  alignas(64) float costs[kSearchBlock];
  block_costs(&index.blocks[static_cast<std::size_t>(block) * kFeatureCount * kSearchBlock], q.features.data(), costs);
  best.costed += kSearchBlock;
  const int first = block * kSearchBlock;
  for (int i = 0; i < kSearchBlock; ++i) {
    const int frame = first + i;
    if (!matches(index.tags[frame], q) || (frame >= q.exclude_begin && frame < q.exclude_end)) continue;
    if (costs[i] < best.cost || (costs[i] == best.cost && best.frame >= 0 && frame < best.frame))
      best.cost = costs[i], best.frame = frame;
  }
}

// The smallest and largest features of each box of `size` frames (the frames that may match only) and the
// union of their tags, the boxes in groups of kSearchBlock (kBoxBlockFloats each).
void box_blocks(std::span<const float> features, const std::vector<std::uint64_t>& tags, int frame_count, int size,
                std::vector<float>& blocks, std::vector<std::uint64_t>& box_tags) {
  const std::size_t groups = (static_cast<std::size_t>(frame_count) + size * kSearchBlock - 1) / (size * kSearchBlock);
  blocks.resize(groups * kBoxBlockFloats);
  for (std::size_t g = 0; g < groups; ++g) {
    float* group = &blocks[g * kBoxBlockFloats];
    std::fill(group, group + kBoxBlockFloats / 2, INFINITY);
    std::fill(group + kBoxBlockFloats / 2, group + kBoxBlockFloats, -INFINITY);
  }
  box_tags.assign(groups * kSearchBlock, 0);
  for (int f = 0; f < frame_count; ++f) {
    if (tags[f] == 0) continue;  // never matched: its features need not widen the box
    const int box = f / size;
    box_tags[box] |= tags[f];
    float* smallest = &blocks[static_cast<std::size_t>(box / kSearchBlock) * kBoxBlockFloats + box % kSearchBlock];
    float* largest = smallest + kFeatureCount * kSearchBlock;
    for (int k = 0; k < kFeatureCount; ++k) {
      const float v = features[static_cast<std::size_t>(f) * kFeatureCount + k];
      smallest[k * kSearchBlock] = std::min(smallest[k * kSearchBlock], v);
      largest[k * kSearchBlock] = std::max(largest[k * kSearchBlock], v);
    }
  }
}

}  // namespace

MotionSearchIndex build_search_index(const MotionDatabase& db, std::span<const float> features) {
  simd_target();  // MARIONETTE_SIMD's limit applies from the first search on
  MotionSearchIndex index;
  const int n = db.frame_count();
  index.frame_count = n;
  const int blocks = (n + kSearchBlock - 1) / kSearchBlock;
  index.blocks.assign(static_cast<std::size_t>(blocks) * kFeatureCount * kSearchBlock, 0.0f);
  for (int f = 0; f < n; ++f)
    for (int k = 0; k < kFeatureCount; ++k)
      index.blocks[(static_cast<std::size_t>(f / kSearchBlock) * kFeatureCount + k) * kSearchBlock + f % kSearchBlock] =
          features[static_cast<std::size_t>(f) * kFeatureCount + k];
  index.tags.assign(static_cast<std::size_t>(blocks) * kSearchBlock, 0);
  const int margin = static_cast<int>(std::lround(kRangeEndMargin * db.fps));
  for (const MotionRange& r : db.ranges)
    for (int f = r.begin; f < std::max(r.begin + 1, r.end - margin); ++f)
      index.tags[f] = db.tags[f] | std::uint64_t{1} << (kContactTagShift + (db.contacts[f] & 3));
  box_blocks(features, index.tags, n, kSearchBlock, index.small_blocks, index.small_tags);
  box_blocks(features, index.tags, n, kSearchLargeBox, index.large_blocks, index.large_tags);
  return index;
}

bool MotionSearchJob::validate() const {
  if (!index || !result || std::isnan(query.cost_to_beat)) return false;
  const auto count = [](std::size_t items, std::size_t per) { return (items + per - 1) / per; };
  const std::size_t n = static_cast<std::size_t>(std::max(index->frame_count, 0));
  const std::size_t larges = count(n, kSearchLargeBox), large_groups = count(larges, kSearchBlock);
  return index->blocks.size() == count(n, kSearchBlock) * kFeatureCount * kSearchBlock &&
         index->tags.size() == count(n, kSearchBlock) * kSearchBlock &&
         index->small_blocks.size() == larges * kBoxBlockFloats && index->small_tags.size() == larges * kSearchBlock &&
         index->large_blocks.size() == large_groups * kBoxBlockFloats &&
         index->large_tags.size() == large_groups * kSearchBlock;
}

bool MotionSearchJob::run() const {
  if (!validate()) return false;
  const MotionSearchIndex& x = *index;
  Best best;
  best.cost = query.cost_to_beat;
  const int blocks = (x.frame_count + kSearchBlock - 1) / kSearchBlock;
  if (method == SearchMethod::BruteForce) {
    for (int b = 0; b < blocks; ++b) cost_block(x, query, b, best);
  } else {
    const float* q = query.features.data();
    // Every large box's bound, then the boxes that can hold a better frame, nearest first.
    const std::size_t large_count = x.large_tags.size();
    thread_local std::vector<float> bounds;
    thread_local std::vector<std::pair<float, int>> order;
    bounds.resize(large_count);
    for (std::size_t group = 0; group * kSearchBlock < large_count; ++group)
      box_block_bounds(&x.large_blocks[group * kBoxBlockFloats], q, &bounds[group * kSearchBlock]);
    order.clear();
    for (std::size_t large = 0; large < large_count; ++large)
      if (matches(x.large_tags[large], query) && bounds[large] <= best.prune_limit())
        order.emplace_back(bounds[large], static_cast<int>(large));
    std::sort(order.begin(), order.end());
    alignas(64) float small_bounds[kSearchBlock];
    for (const auto& [bound, large] : order) {
      if (bound > best.prune_limit()) break;  // and so are all after it
      box_block_bounds(&x.small_blocks[static_cast<std::size_t>(large) * kBoxBlockFloats], q, small_bounds);
      for (int i = 0; i < kSearchBlock; ++i) {
        const int small = large * kSearchBlock + i;
        if (small_bounds[i] <= best.prune_limit() && matches(x.small_tags[small], query))
          cost_block(x, query, small, best);
      }
    }
  }
  *result = {best.frame, best.frame >= 0 ? best.cost : INFINITY, best.costed};
  return true;
}

}  // namespace marionette
