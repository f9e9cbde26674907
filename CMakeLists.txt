cmake_minimum_required(VERSION 3.25)
project(marionette VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ccache (installed by scripts/setup.sh) when present; its cache lives outside the clone (~/.cache/ccache).
find_program(MARIONETTE_CCACHE ccache)
if(MARIONETTE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MARIONETTE_CCACHE})
endif()

option(MARIONETTE_WERROR "Treat warnings as errors" OFF)
option(MARIONETTE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(MARIONETTE_FUZZ "Build libFuzzer harnesses (clang only)" OFF)
option(MARIONETTE_TESTS "Build the unit tests" ON)
option(MARIONETTE_BENCH "Build the Google Benchmark binaries" ON)
set(MARIONETTE_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Shared real-world test data (BVH, glTF, FBX, COLLADA); tests skip when absent")
set(MARIONETTE_MEDIA_DIR "/usr/share/doc/opencv-doc/examples/data" CACHE PATH
    "Real photos and videos (Debian's opencv-doc: messi5.jpg, vtest.avi); media tests and benchmarks skip when absent")
set(MARIONETTE_MODELS_DIR "$ENV{HOME}/.cache/marionette/models/mediapipe-pose-0.5.1675469404" CACHE PATH
    "MediaPipe Pose's models (scripts/fetch_models.sh); the pose estimator's tests skip when absent")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)

add_library(marionette_warnings INTERFACE)
target_compile_options(marionette_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${MARIONETTE_WERROR}>:-Werror>
                       # GCC 12 reports std::string concatenation falsely (GCC bug 105329).
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

if(MARIONETTE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MARIONETTE_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)
if(MARIONETTE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MARIONETTE_BENCH)
  add_subdirectory(bench)
endif()
if(MARIONETTE_FUZZ)
  add_subdirectory(fuzz)
endif()
