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

}  // namespace marionette::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace marionette {
namespace detail {
HWY_EXPORT(BlockCosts);
}  // namespace detail

void block_costs(const float* block, const float* query, float* costs) {
  HWY_DYNAMIC_DISPATCH(detail::BlockCosts)(block, query, costs);
}

}  // namespace marionette
#endif
