#pragma once
// The one place that decides which instruction set the SIMD code may use: the best this CPU has, or at most
// what MARIONETTE_SIMD names (scalar, sse4, avx2, avx512), or what a test or benchmark forces. Highway's
// dynamic dispatch (skinning) and the hand-written BVH row parsers both follow it.
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace marionette {

// Ordered: each target includes the ones before it.
enum class SimdTarget { Scalar, Sse4, Avx2, Avx512 };

inline constexpr SimdTarget kSimdTargets[] = {SimdTarget::Scalar, SimdTarget::Sse4, SimdTarget::Avx2,
                                              SimdTarget::Avx512};

std::string_view simd_target_name(SimdTarget target);  // "scalar", "sse4", "avx2", "avx512"
std::optional<SimdTarget> parse_simd_target(std::string_view name);

// Whether the CPU runs every instruction the target's code uses (SSE4: SSSE3, SSE4.1, SSE4.2, POPCNT; AVX2:
// also AVX, AVX2, FMA, BMI, BMI2; AVX-512: also F, BW, VL, DQ, CD).
bool cpu_supports(SimdTarget target);
// The best target the CPU supports at or below `limit`.
SimdTarget best_supported(SimdTarget limit = SimdTarget::Avx512);
// The targets this CPU supports, scalar first.
std::span<const SimdTarget> supported_simd_targets();

// The target in force. On first use it is best_supported(MARIONETTE_SIMD), or the CPU's best where the
// variable is unset or empty; throws std::invalid_argument (naming the allowed values) for any other value.
SimdTarget simd_target();
// MARIONETTE_SIMD's problem, when it holds a value that is not a target name: what simd_target() would throw.
std::optional<std::string> simd_environment_error();
// Forces best_supported(limit) for everything that dispatches from now on (tests and benchmarks; not to be
// called while other threads run SIMD code). Returns the target now in force.
SimdTarget set_simd_target(SimdTarget limit);

// The CPU's brand string (cpuid), such as "AMD EPYC 7B13 64-Core Processor", or "unknown".
std::string cpu_model();

}  // namespace marionette
