# libFuzzer harnesses, built by the "fuzz" preset (clang; everything compiled with
# -fsanitize=fuzzer-no-link,address,undefined by the top-level CMakeLists.txt). Each harness links libFuzzer's
# main with -fsanitize=fuzzer; scripts/test.sh runs each for a bounded time. Run one by hand with, for example:
#   build/fuzz/fuzz/fuzz_bvh -max_len=4096 -timeout=5 -dict=fuzz/bvh.dict CORPUS tests/data/bvh_malformed tests/data/bvh_valid
function(marionette_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} marionette_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

marionette_fuzzer(bvh marionette::bvh)
marionette_fuzzer(gltf marionette::gltf)          # .gltf and .glb
marionette_fuzzer(course marionette::course)     # .bvhobj, .names, .weights
marionette_fuzzer(project marionette::project)   # animation projects (keys on a character)
marionette_fuzzer(limits marionette::io marionette::character)  # joint limits (FILE.limits.json)
marionette_fuzzer(humanoid_map marionette::io marionette::character marionette::retarget)  # humanoid maps (--map)
marionette_fuzzer(match_script marionette::io)   # headless motion-matching input (match run --input)
marionette_fuzzer(motion_database marionette::io)  # motion-matching databases (.mmdb)
marionette_fuzzer(pose_prior marionette::io marionette::character)  # pose priors (PRIOR.json, ik --prior)
marionette_fuzzer(keypoints marionette::io)  # COCO, OpenPose and landmarks files (capture --keypoints)
marionette_fuzzer(tflite marionette::nn)  # TensorFlow Lite models (.tflite), run by the reference code
