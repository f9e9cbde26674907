// The search's SIMD kernel. Highway compiles this file once per target (foreach_target.h includes it again for
// each) and dispatches to the target platform/simd_target.hpp allows.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "marionette/motion_matching/motion_search_kernels.cpp"
#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

#include "marionette/motion_matching/motion_search.hpp"

HWY_BEFORE_NAMESPACE();
namespace marionette::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void BlockCosts(const float* block, const float* query, float* costs) {
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  for (std::size_t begin = 0; begin < kSearchBlock; begin += lanes) {
    // Mul then Add, never MulAdd: the scalar sums of the tests and of the lower bounds round the same way.
    auto sum = hn::Zero(d);
    for (int k = 0; k < kFeatureCount; ++k) {
      const auto difference = hn::Sub(hn::LoadU(d, block + k * kSearchBlock + begin), hn::Set(d, query[k]));
      sum = hn::Add(sum, hn::Mul(difference, difference));
    }
    hn::StoreU(sum, d, costs + begin);
  }
}

// The lower bounds of kSearchBlock boxes laid out like a block of frames (feature-major: kFeatureCount rows of
// smallest values, then as many of largest): the squared distance from the query to each box, summed feature
// by feature in order, so that each bound rounds like the costs of the frames inside.
void BoxBlockBounds(const float* boxes, const float* query, float* bounds) {
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  const float* largest = boxes + kFeatureCount * kSearchBlock;
  for (std::size_t begin = 0; begin < kSearchBlock; begin += lanes) {
    auto sum = hn::Zero(d);
    for (int k = 0; k < kFeatureCount; ++k) {
      const auto q = hn::Set(d, query[k]);
      const auto below = hn::Sub(hn::LoadU(d, boxes + k * kSearchBlock + begin), q);
      const auto above = hn::Sub(q, hn::LoadU(d, largest + k * kSearchBlock + begin));
      const auto distance = hn::Max(hn::Max(below, above), hn::Zero(d));
      sum = hn::Add(sum, hn::Mul(distance, distance));
    }
    hn::StoreU(sum, d, bounds + begin);
  }
}

}  // namespace marionette::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace marionette {
namespace detail {
HWY_EXPORT(BlockCosts);
HWY_EXPORT(BoxBlockBounds);
}  // namespace detail

void box_block_bounds(const float* boxes, const float* query, float* bounds) {
  HWY_DYNAMIC_DISPATCH(detail::BoxBlockBounds)(boxes, query, bounds);
}

void block_costs(const float* block, const float* query, float* costs) {
  HWY_DYNAMIC_DISPATCH(detail::BlockCosts)(block, query, costs);
}

}  // namespace marionette
#endif
