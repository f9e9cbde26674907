// MARIONETTE_SIMD and what the program reports of the machine: `info --system` and every bench's JSON name
// the CPU, the SIMD target in force and the threads; a value that is no target is a usage error.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "marionette/platform/simd_target.hpp"
#include "support/program.hpp"

namespace marionette {
namespace {

using json = nlohmann::ordered_json;

testing::Result run_with_simd(const std::vector<std::string>& args, const std::string& simd) {
  std::vector<std::string> argv = {testing::marionette_bin()};
  argv.insert(argv.end(), args.begin(), args.end());
  return testing::run(argv, {"MARIONETTE_SIMD=" + simd}, {.timeout_s = 60});
}

TEST(SimdCli, InfoSystemNamesTheCpuTheTargetAndTheThreads) {
  for (const SimdTarget limit : kSimdTargets) {
    const testing::Result r = run_with_simd({"info", "--system", "--json"}, std::string(simd_target_name(limit)));
    ASSERT_EQ(r.code, 0) << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j.at("cpu"), cpu_model());
    // The best this CPU has at or below the limit.
    EXPECT_EQ(j.at("simd_target"), simd_target_name(best_supported(limit)));
    EXPECT_GE(j.at("threads").get<int>(), 1);
  }
  const testing::Result text = run_with_simd({"info", "--system"}, "");  // unset: the CPU's best
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("simd target: " + std::string(simd_target_name(best_supported()))), std::string::npos)
      << text.out;
}

TEST(SimdCli, BenchReportsWhatItRanOn) {
  const testing::Result r =
      run_with_simd({"bench", "skin", "--synthetic", "2000", "--threads", "2", "--seconds", "0.05"}, "sse4");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("cpu"), cpu_model());
  EXPECT_EQ(j.at("simd_target"), simd_target_name(best_supported(SimdTarget::Sse4)));
  EXPECT_EQ(j.at("threads"), 2);
}

TEST(SimdCli, AValueThatIsNoTargetIsAUsageError) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"info", "--system"}, {"bench", "skin", "--synthetic", "100", "--seconds", "0.01"}}) {
    const testing::Result r = run_with_simd(args, "avx3");
    EXPECT_EQ(r.code, 2) << args[0];
    EXPECT_EQ(r.err, "marionette: MARIONETTE_SIMD: expected one of scalar, sse4, avx2, avx512, found \"avx3\"\n");
    EXPECT_TRUE(r.out.empty());
  }
  // --system describes the machine, not a file.
  EXPECT_EQ(run_with_simd({"info", "--system", "builtin:"}, "").code, 2);
}

}  // namespace
}  // namespace marionette
