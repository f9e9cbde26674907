#include "marionette/motion_matching/motion_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "marionette/platform/simd_target.hpp"

namespace marionette {
namespace {

constexpr int kSmallPerLarge = kSearchLargeBox / kSearchBlock;

// A box's lower bound: the squared distance from the query to the box, feature by feature in order. Each
// term is at most the term of any frame in the box and rounds no higher, so the bound never exceeds a cost.
float box_bound(const float* box, const float* query, float limit) {
  float bound = 0.0f;
  for (int k = 0; k < kFeatureCount; ++k) {
    const float below = box[k] - query[k], above = query[k] - box[kPaddedFeatures + k];
    const float d = std::max(std::max(below, above), 0.0f);
    bound += d * d;
    if (bound > limit) break;  // already out: the rest can only add
  }
  return bound;
}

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

void boxes_of(std::span<const float> features, const std::vector<std::uint64_t>& tags, int frame_count, int size,
              std::vector<float>& boxes, std::vector<std::uint64_t>& box_tags) {
  const int count = (frame_count + size - 1) / size;
  boxes.assign(static_cast<std::size_t>(count) * 2 * kPaddedFeatures, 0.0f);
  box_tags.assign(count, 0);
  for (int b = 0; b < count; ++b) {
    float* box = &boxes[static_cast<std::size_t>(b) * 2 * kPaddedFeatures];
    for (int k = 0; k < kFeatureCount; ++k) box[k] = INFINITY, box[kPaddedFeatures + k] = -INFINITY;
    for (int f = b * size; f < std::min((b + 1) * size, frame_count); ++f) {
      if (tags[f] == 0) continue;  // never matched: its features need not widen the box
      box_tags[b] |= tags[f];
      for (int k = 0; k < kFeatureCount; ++k) {
        const float v = features[static_cast<std::size_t>(f) * kFeatureCount + k];
        box[k] = std::min(box[k], v);
        box[kPaddedFeatures + k] = std::max(box[kPaddedFeatures + k], v);
      }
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
  boxes_of(features, index.tags, n, kSearchBlock, index.small_boxes, index.small_tags);
  std::vector<float> large;
  boxes_of(features, index.tags, n, kSearchLargeBox, large, index.large_tags);
  const std::size_t groups = (index.large_tags.size() + kSearchBlock - 1) / kSearchBlock;
  index.large_blocks.assign(groups * 2 * kFeatureCount * kSearchBlock, INFINITY);  // padding: never near
  for (std::size_t b = 0; b < index.large_tags.size(); ++b)
    for (int k = 0; k < kFeatureCount; ++k)
      for (int side = 0; side < 2; ++side)
        index.large_blocks[((b / kSearchBlock * 2 + side) * kFeatureCount + k) * kSearchBlock + b % kSearchBlock] =
            large[b * 2 * kPaddedFeatures + side * kPaddedFeatures + k];
  return index;
}

bool MotionSearchJob::validate() const {
  return index && result &&
         index->blocks.size() == static_cast<std::size_t>((index->frame_count + kSearchBlock - 1) / kSearchBlock) *
                                     kFeatureCount * kSearchBlock &&
         !std::isnan(query.cost_to_beat);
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
    bounds.resize((large_count + kSearchBlock - 1) / kSearchBlock * kSearchBlock);
    for (std::size_t group = 0; group * kSearchBlock < large_count; ++group)
      box_block_bounds(&x.large_blocks[group * 2 * kFeatureCount * kSearchBlock], q, &bounds[group * kSearchBlock]);
    order.clear();
    for (std::size_t large = 0; large < large_count; ++large)
      if (matches(x.large_tags[large], query) && bounds[large] <= best.prune_limit())
        order.emplace_back(bounds[large], static_cast<int>(large));
    std::sort(order.begin(), order.end());
    for (const auto& [bound, large] : order) {
      if (bound > best.prune_limit()) break;  // and so are all after it
      for (int small = large * kSmallPerLarge; small < std::min((large + 1) * kSmallPerLarge, blocks); ++small) {
        if (!matches(x.small_tags[small], query)) continue;
        if (box_bound(&x.small_boxes[static_cast<std::size_t>(small) * 2 * kPaddedFeatures], q, best.prune_limit()) >
            best.prune_limit())
          continue;
        cost_block(x, query, small, best);
      }
    }
  }
  *result = {best.frame, best.frame >= 0 ? best.cost : INFINITY, best.costed};
  return true;
}

}  // namespace marionette
