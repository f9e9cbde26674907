#include "marionette/platform/simd_target.hpp"

#include <algorithm>
#include <cstdlib>

#include <gtest/gtest.h>
#include <hwy/targets.h>

namespace marionette {
namespace {

TEST(SimdTarget, NamesRoundTripAndNothingElseParses) {
  for (const SimdTarget t : kSimdTargets) EXPECT_EQ(parse_simd_target(simd_target_name(t)), t);
  for (const char* bad : {"", "AVX2", "sse2", "avx3", "avx2 ", "native"}) EXPECT_FALSE(parse_simd_target(bad)) << bad;
}

TEST(SimdTarget, TheSupportedTargetsAreWhatTheCpuRuns) {
  const auto supported = supported_simd_targets();
  ASSERT_FALSE(supported.empty());
  EXPECT_EQ(supported.front(), SimdTarget::Scalar);
  for (const SimdTarget t : kSimdTargets) {
    const bool listed = std::find(supported.begin(), supported.end(), t) != supported.end();
    EXPECT_EQ(listed, cpu_supports(t)) << simd_target_name(t);
    // The best at or below t: t itself where supported, else something lower.
    EXPECT_LE(static_cast<int>(best_supported(t)), static_cast<int>(t));
    EXPECT_TRUE(cpu_supports(best_supported(t)));
    if (listed) {
      EXPECT_EQ(best_supported(t), t);
    }
  }
#if defined(__x86_64__)
  EXPECT_TRUE(cpu_supports(SimdTarget::Sse4));  // every x86-64 CPU the project runs on
#endif
}

// Forcing a target stops Highway's dispatch above it, and lifting the limit restores the CPU's best.
TEST(SimdTarget, ForcingATargetLimitsHighwaysDispatch) {
  constexpr std::int64_t kAboveSse4 = HWY_AVX2 | HWY_AVX3 | HWY_AVX3_DL;
  constexpr std::int64_t kAboveAvx2 = HWY_AVX3 | HWY_AVX3_DL;
  for (const SimdTarget t : supported_simd_targets()) {
    ASSERT_EQ(set_simd_target(t), t);
    EXPECT_EQ(simd_target(), t);
    const std::int64_t highway = hwy::SupportedTargets();
    switch (t) {
      case SimdTarget::Scalar: EXPECT_EQ(highway & (HWY_SSSE3 | HWY_SSE4 | kAboveSse4), 0); break;
      case SimdTarget::Sse4:
        EXPECT_EQ(highway & kAboveSse4, 0);
        EXPECT_NE(highway & HWY_SSE4, 0);
        break;
      case SimdTarget::Avx2:
        EXPECT_EQ(highway & kAboveAvx2, 0);
        EXPECT_NE(highway & HWY_AVX2, 0);
        break;
      case SimdTarget::Avx512: EXPECT_NE(highway & HWY_AVX3, 0); break;
    }
  }
  EXPECT_EQ(set_simd_target(SimdTarget::Avx512), best_supported());
}

TEST(SimdTarget, AValueOfMarionetteSimdThatIsNoTargetIsAnError) {
  ASSERT_EQ(::setenv("MARIONETTE_SIMD", "avx3", 1), 0);
  const std::optional<std::string> error = simd_environment_error();
  ASSERT_TRUE(error);
  EXPECT_EQ(*error, "MARIONETTE_SIMD: expected one of scalar, sse4, avx2, avx512, found \"avx3\"");
  ASSERT_EQ(::setenv("MARIONETTE_SIMD", "sse4", 1), 0);
  EXPECT_FALSE(simd_environment_error());
  ASSERT_EQ(::unsetenv("MARIONETTE_SIMD"), 0);
  EXPECT_FALSE(simd_environment_error());
}

TEST(SimdTarget, TheCpuHasAModelName) { EXPECT_FALSE(cpu_model().empty()); }

}  // namespace
}  // namespace marionette
