find_package(GTest REQUIRED)
include(GoogleTest)

add_library(marionette_test_support INTERFACE)
target_include_directories(marionette_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(marionette_test_support INTERFACE
  MARIONETTE_DATA_DIR="${MARIONETTE_DATA_DIR}"
  MARIONETTE_MEDIA_DIR="${MARIONETTE_MEDIA_DIR}"
  MARIONETTE_MODELS_DIR="${MARIONETTE_MODELS_DIR}"
  MARIONETTE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(marionette_test_support INTERFACE GTest::gtest GTest::gtest_main)

# One test binary per module folder; tests mirror src/marionette/<module>/.
# OPENGL: the tests open OpenGL (in-process or in the programs they run).
function(marionette_test name)
  cmake_parse_arguments(ARG "OPENGL" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} marionette_test_support marionette_warnings)
  set(properties ENVIRONMENT "MARIONETTE_BIN=$<TARGET_FILE:marionette>")
  if(ARG_OPENGL AND MARIONETTE_SANITIZE)
    # Mesa unloads its drivers at exit, leaving their allocations to LeakSanitizer as leaks from an
    # "<unknown module>" that no suppression can name: leak checks are off where OpenGL is used (ASan's
    # other checks and UBSan stay on).
    list(APPEND properties ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=set:detect_leaks=0")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()

add_subdirectory(platform)
add_subdirectory(math)
add_subdirectory(skeleton)
add_subdirectory(animation)
add_subdirectory(skinning)
add_subdirectory(io)
add_subdirectory(media)
add_subdirectory(bvh)
add_subdirectory(course)
add_subdirectory(gltf)
add_subdirectory(assimp)
add_subdirectory(character)
add_subdirectory(playback)
add_subdirectory(project)
add_subdirectory(cli)
add_subdirectory(render)
add_subdirectory(app)
add_subdirectory(ik)
add_subdirectory(retarget)
add_subdirectory(motion_matching)
add_subdirectory(pose_prior)
add_subdirectory(capture)
add_subdirectory(nn)
add_subdirectory(pose_estimation)
