# libFuzzer harnesses, built by the "fuzz" preset (clang; everything compiled with
# -fsanitize=fuzzer-no-link,address,undefined by the top-level CMakeLists.txt). Each harness links libFuzzer's
# main with -fsanitize=fuzzer. Run one with, for example:
#   build/fuzz/fuzz/fuzz_bvh -max_len=4096 -timeout=5 -dict=fuzz/bvh.dict CORPUS tests/data/bvh_malformed tests/data/bvh_valid
add_executable(fuzz_bvh fuzz_bvh.cpp)
target_link_libraries(fuzz_bvh PRIVATE marionette::io marionette_warnings)
target_link_options(fuzz_bvh PRIVATE -fsanitize=fuzzer)
