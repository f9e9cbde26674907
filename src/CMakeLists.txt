# The library, one target per concern; each links only what it stands on.
function(marionette_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(marionette_${name} STATIC ${ARG_SOURCES})
  add_library(marionette::${name} ALIAS marionette_${name})
  target_include_directories(marionette_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(marionette_${name} PUBLIC ${ARG_DEPS} PRIVATE marionette_warnings)
endfunction()

marionette_library(math SOURCES marionette/math/euler.cpp marionette/math/slerp.cpp marionette/math/decompose.cpp
                   DEPS Eigen3::Eigen)
marionette_library(skeleton SOURCES marionette/skeleton/skeleton.cpp marionette/skeleton/pose.cpp
                   marionette/skeleton/local_to_model.cpp marionette/skeleton/normalization.cpp
                   marionette/skeleton/bind_pose.cpp
                   DEPS marionette::math fmt::fmt)
marionette_library(animation SOURCES marionette/animation/animation.cpp marionette/animation/sampling.cpp
                   marionette/animation/keyframe_sampling.cpp marionette/animation/clip.cpp
                   marionette/animation/retarget.cpp marionette/animation/keys.cpp
                   DEPS marionette::skeleton)
find_package(nlohmann_json 3 REQUIRED)
marionette_library(io SOURCES marionette/io/text_cursor.cpp marionette/io/file.cpp marionette/io/json_input.cpp
                   marionette/io/bvh_motion.cpp marionette/io/bvh_motion_sse41.cpp marionette/io/bvh_motion_avx512.cpp
                   marionette/io/bvh_reader.cpp marionette/io/bvh_writer.cpp marionette/io/unique_names.cpp
                   marionette/io/child_process.cpp
                   DEPS marionette::animation fmt::fmt nlohmann_json::nlohmann_json)
# Inverse kinematics: damped least squares over the chains' Euler angles, and joint limits stored as JSON.
marionette_library(ik SOURCES marionette/ik/ik_solve_job.cpp marionette/ik/joint_limits.cpp marionette/ik/ik_problems.cpp
                   DEPS marionette::skeleton marionette::io)
target_link_libraries(marionette_ik PRIVATE nlohmann_json::nlohmann_json)
marionette_library(character SOURCES marionette/character/character.cpp marionette/character/builtin.cpp
                   marionette/character/builtin_skin.cpp marionette/character/clip_file.cpp
                   DEPS marionette::io marionette::skin_io marionette::assimp_import marionette::gltf)
# Animation projects (keys on a character) live beside load_character, which opens them too.
target_sources(marionette_character PRIVATE marionette/io/project.cpp)
target_link_libraries(marionette_character PRIVATE nlohmann_json::nlohmann_json)

find_package(TBB REQUIRED)
find_package(hwy REQUIRED)
marionette_library(skinning SOURCES marionette/skinning/skinned_mesh.cpp marionette/skinning/dual_quaternion.cpp
                   marionette/skinning/reference_skinning.cpp marionette/skinning/packed_skin.cpp
                   marionette/skinning/skinning_job.cpp marionette/skinning/skinning_kernels.cpp
                   marionette/skinning/synthetic_skin.cpp
                   DEPS marionette::math fmt::fmt TBB::tbb hwy::hwy)

# Skinned meshes from files: what every mesh importer ends with, and the course format (BVH + OBJ + weights
# + names).
marionette_library(skin_io SOURCES marionette/io/imported_mesh.cpp marionette/io/course_reader.cpp
                   DEPS marionette::io marionette::skinning)
# FBX and COLLADA through assimp: the only library that links it.
find_package(assimp REQUIRED)
marionette_library(assimp_import SOURCES marionette/io/assimp_reader.cpp marionette/io/assimp_scene_wire.cpp DEPS marionette::skin_io)
target_link_libraries(marionette_assimp_import PRIVATE assimp::assimp)
# glTF 2.0 through tinygltf (its implementation compiled once, in gltf_tinygltf.cpp) and draco, for
# KHR_draco_mesh_compression: the only library that links them.
find_package(nlohmann_json 3 REQUIRED)
find_package(draco REQUIRED)
marionette_library(gltf SOURCES marionette/io/gltf_reader.cpp marionette/io/gltf_accessor.cpp
                   marionette/io/gltf_draco.cpp marionette/io/gltf_tinygltf.cpp marionette/io/gltf_writer.cpp
                   DEPS marionette::skin_io)
target_link_libraries(marionette_gltf PRIVATE draco::draco nlohmann_json::nlohmann_json)

# The SSE4.1 and AVX-512 row parsers; bvh_motion.cpp calls each only where the CPU has its instructions.
set_source_files_properties(marionette/io/bvh_motion_sse41.cpp PROPERTIES COMPILE_OPTIONS "-msse4.1;-mpopcnt")
set_source_files_properties(marionette/io/bvh_motion_avx512.cpp PROPERTIES COMPILE_OPTIONS
                            "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-mavx512cd;-mavx512vbmi;-mavx512vbmi2;-mpopcnt")

# Drawing: OpenGL 3.3 core through libepoxy (GLX or EGL), windowless contexts, PNG; then the GLFW + Dear ImGui
# app. Imported targets' headers (imgui, stb) are SYSTEM includes.
find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
marionette_library(render SOURCES marionette/render/gl.cpp marionette/render/context.cpp
                   marionette/render/camera.cpp marionette/render/animated_character.cpp
                   marionette/render/shaders.cpp marionette/render/renderer.cpp marionette/render/offscreen.cpp
                   marionette/render/timers.cpp
                   DEPS marionette::character marionette::skinning PkgConfig::EPOXY PkgConfig::STB glfw)
marionette_library(app SOURCES app/app.cpp app/controls.cpp app/files.cpp app/gui.cpp app/ik_tool.cpp app/timeline.cpp
                   DEPS marionette::render marionette::ik PkgConfig::IMGUI glfw nlohmann_json::nlohmann_json)

add_subdirectory(cli)
