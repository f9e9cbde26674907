find_package(benchmark REQUIRED)

# Google Benchmark binaries, mirroring src/marionette/<module>/. Shared data through MARIONETTE_DATA_DIR.
function(marionette_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_definitions(${name} PRIVATE MARIONETTE_DATA_DIR="${MARIONETTE_DATA_DIR}")
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark benchmark::benchmark_main
                        marionette_warnings)
endfunction()

add_subdirectory(bvh)
add_subdirectory(animation)
add_subdirectory(skinning)
add_subdirectory(ik)
add_subdirectory(retarget)
add_subdirectory(motion_matching)
add_subdirectory(pose_prior)
add_subdirectory(media)
add_subdirectory(capture)
add_subdirectory(pose_estimation)
