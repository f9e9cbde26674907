#include "marionette/platform/simd_target.hpp"

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <hwy/targets.h>

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#endif

namespace marionette {
namespace {

constexpr std::string_view kNames[] = {"scalar", "sse4", "avx2", "avx512"};

// The Highway targets above `target`: those it must not dispatch to.
std::int64_t highway_targets_above(SimdTarget target) {
  switch (target) {
    case SimdTarget::Scalar: return HWY_SSSE3 | HWY_SSE4 | HWY_AVX2 | HWY_AVX3 | HWY_AVX3_DL;
    case SimdTarget::Sse4: return HWY_AVX2 | HWY_AVX3 | HWY_AVX3_DL;
    case SimdTarget::Avx2: return HWY_AVX3 | HWY_AVX3_DL;
    case SimdTarget::Avx512: return 0;
  }
  return 0;
}

std::string allowed_values() {
  std::string out;
  for (std::string_view name : kNames) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

std::optional<SimdTarget> environment_limit() {
  const char* value = std::getenv("MARIONETTE_SIMD");
  if (value == nullptr || *value == '\0') return SimdTarget::Avx512;
  return parse_simd_target(value);
}

// -1 until first use.
std::atomic<int> current{-1};

SimdTarget apply(SimdTarget limit) {
  const SimdTarget target = best_supported(limit);
  hwy::DisableTargets(highway_targets_above(target));
  current.store(static_cast<int>(target));
  return target;
}

}  // namespace

std::string_view simd_target_name(SimdTarget target) { return kNames[static_cast<int>(target)]; }

std::optional<SimdTarget> parse_simd_target(std::string_view name) {
  for (SimdTarget t : kSimdTargets)
    if (simd_target_name(t) == name) return t;
  return std::nullopt;
}

bool cpu_supports(SimdTarget target) {
#if defined(__x86_64__) || defined(__i386__)
  static const bool sse4 = __builtin_cpu_supports("ssse3") && __builtin_cpu_supports("sse4.1") &&
                           __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("popcnt");
  static const bool avx2 = sse4 && __builtin_cpu_supports("avx") && __builtin_cpu_supports("avx2") &&
                           __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
                           __builtin_cpu_supports("bmi2");
  static const bool avx512 = avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
                             __builtin_cpu_supports("avx512cd");
  switch (target) {
    case SimdTarget::Scalar: return true;
    case SimdTarget::Sse4: return sse4;
    case SimdTarget::Avx2: return avx2;
    case SimdTarget::Avx512: return avx512;
  }
  return false;
#else
  return target == SimdTarget::Scalar;
#endif
}

SimdTarget best_supported(SimdTarget limit) {
  for (int t = static_cast<int>(limit); t > 0; --t)
    if (cpu_supports(static_cast<SimdTarget>(t))) return static_cast<SimdTarget>(t);
  return SimdTarget::Scalar;
}

std::span<const SimdTarget> supported_simd_targets() {
  static const std::vector<SimdTarget> targets = [] {
    std::vector<SimdTarget> out;
    for (SimdTarget t : kSimdTargets)
      if (cpu_supports(t)) out.push_back(t);
    return out;
  }();
  return targets;
}

std::optional<std::string> simd_environment_error() {
  if (environment_limit()) return std::nullopt;
  return "MARIONETTE_SIMD: expected one of " + allowed_values() + ", found \"" + std::getenv("MARIONETTE_SIMD") + "\"";
}

SimdTarget simd_target() {
  const int target = current.load();
  if (target >= 0) return static_cast<SimdTarget>(target);
  const std::optional<SimdTarget> limit = environment_limit();
  if (!limit) throw std::invalid_argument(*simd_environment_error());
  return apply(*limit);
}

SimdTarget set_simd_target(SimdTarget limit) { return apply(limit); }

std::string cpu_model() {
#if defined(__x86_64__) || defined(__i386__)
  unsigned registers[12] = {};
  if (static_cast<unsigned>(__get_cpuid_max(0x80000000u, nullptr)) >= 0x80000004u) {  // int in clang, unsigned in GCC
    for (unsigned leaf = 0; leaf < 3; ++leaf)
      __get_cpuid(0x80000002u + leaf, &registers[4 * leaf], &registers[4 * leaf + 1], &registers[4 * leaf + 2],
                  &registers[4 * leaf + 3]);
    char brand[sizeof registers + 1] = {};
    std::memcpy(brand, registers, sizeof registers);
    std::string model(brand);
    // Some CPUs pad the string with spaces.
    model.erase(0, model.find_first_not_of(' '));
    model.erase(model.find_last_not_of(' ') + 1);
    if (!model.empty()) return model;
  }
#endif
  return "unknown";
}

}  // namespace marionette
