# The library, one target per concern; each links only what it stands on.
function(marionette_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(marionette_${name} STATIC ${ARG_SOURCES})
  add_library(marionette::${name} ALIAS marionette_${name})
  target_include_directories(marionette_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(marionette_${name} PUBLIC ${ARG_DEPS} PRIVATE marionette_warnings)
endfunction()

# The layers, bottom up; nothing below knows what is above it:
#   platform                                                the SIMD target in force (CPU, MARIONETTE_SIMD)
#   math -> skeleton -> animation -> skinning, ik           the core: no files, no JSON, no InputError (skeleton
#                                                           holds ChannelLayout, BVH's channels per joint, apart
#                                                           from Skeleton: ik needs the joints' editing orders)
#                          animation, ik -> retarget        (retarget: humanoid maps, motion between skeletons)
#                                       -> motion_matching  (mocap databases, their search, the controller)
#                                       -> pose_prior       (poses learned from mocap: PCA, GPLVM; style IK)
#                          pose_prior, retarget -> capture (body landmarks; fitting them onto a skeleton)
#   nn -> pose_estimation (with capture, media)             neural networks: .tflite models run by XNNPACK or
#                                                           by plain reference code; MediaPipe Pose's detector,
#                                                           landmark model and tracking (InputError from io's
#                                                           header only: nn stands on XNNPACK and FlatBuffers)
#   -> io                                                   format-independent reading and writing: files,
#                                                           text and JSON cursors, InputError, the mesh every
#                                                           importer ends with, joint-limits and humanoid-map
#                                                           files, match scripts, motion databases (.mmdb),
#                                                           pose priors (PRIOR.json), keypoints (COCO,
#                                                           OpenPose, our landmarks file: capture's landmarks)
#   -> bvh, course, gltf, assimp                            one folder per file format
#   -> media                                                video (FFmpeg), image files (stb), the capture's
#                                                           frame sources, overlays drawn on frames (render
#                                                           writes its PNGs through media)
#   -> character                                            load_character: a character from any of them
#   -> playback                                             a character's per-frame state (sample, FK, skin)
#   -> project                                              animation projects (keys on a character) and
#                                                           open_document, which opens a project or a character
#   -> render -> app, cli
# One folder per format rather than one io target, so that assimp (FBX, COLLADA), tinygltf and draco (glTF) are
# linked only by what reads those files: a BVH tool or the BVH fuzzer stands on io and bvh alone.
find_package(hwy REQUIRED)
marionette_library(platform SOURCES marionette/platform/simd_target.cpp DEPS hwy::hwy)
marionette_library(math SOURCES marionette/math/euler.cpp marionette/math/slerp.cpp marionette/math/decompose.cpp
                   DEPS Eigen3::Eigen)
marionette_library(skeleton SOURCES marionette/skeleton/skeleton.cpp marionette/skeleton/channel_layout.cpp
                   marionette/skeleton/pose.cpp
                   marionette/skeleton/local_to_model.cpp marionette/skeleton/normalization.cpp
                   marionette/skeleton/bind_pose.cpp
                   DEPS marionette::math fmt::fmt)
marionette_library(animation SOURCES marionette/animation/channel_clip.cpp marionette/animation/channel_animation.cpp
                   marionette/animation/sampling.cpp
                   marionette/animation/raw_track_clip.cpp
                   marionette/animation/track_animation.cpp marionette/animation/clip.cpp
                   marionette/animation/retarget.cpp marionette/animation/keys.cpp
                   marionette/animation/pose_keys_animation.cpp marionette/animation/bake.cpp
                   DEPS marionette::skeleton)
find_package(TBB REQUIRED)
marionette_library(skinning SOURCES marionette/skinning/skinned_mesh.cpp marionette/skinning/dual_quaternion.cpp
                   marionette/skinning/reference_skinning.cpp marionette/skinning/packed_skin.cpp
                   marionette/skinning/skinning_job.cpp marionette/skinning/skinning_kernels.cpp
                   marionette/skinning/synthetic_skin.cpp
                   DEPS marionette::math marionette::platform fmt::fmt TBB::tbb hwy::hwy)
# Inverse kinematics: damped least squares over the chains' Euler angles, within per-joint limits, and the
# analytic two-bone solve (foot locking).
marionette_library(ik SOURCES marionette/ik/ik_solve_job.cpp marionette/ik/joint_limits.cpp
                   marionette/ik/ik_problems.cpp marionette/ik/two_bone_ik.cpp marionette/ik/effector_tracking.cpp
                   DEPS marionette::skeleton)
# Retargeting between skeletons: humanoid maps found from topology and the rest pose, the per-frame job.
marionette_library(retarget SOURCES marionette/retarget/humanoid_map.cpp marionette/retarget/retarget_job.cpp marionette/retarget/reference_geometry.cpp
                   marionette/retarget/retarget_clip.cpp
                   DEPS marionette::animation marionette::ik fmt::fmt)
# Motion matching: databases of mocap frames with features, their search, and the controller that plays them.
marionette_library(motion_matching SOURCES marionette/motion_matching/motion_tags.cpp
                   marionette/motion_matching/motion_database.cpp marionette/motion_matching/mirror.cpp
                   marionette/motion_matching/motion_search.cpp marionette/motion_matching/motion_search_kernels.cpp
                   marionette/motion_matching/matching_character.cpp marionette/motion_matching/matching_run.cpp
                   DEPS marionette::retarget marionette::ik marionette::platform fmt::fmt hwy::hwy)
# Pose priors: features of a pose, Gaussian (PCA) and scaled GPLVM models learned by L-BFGS-B (LBFGSpp, header
# only), and the prior style IK solves with.
marionette_library(pose_prior SOURCES marionette/pose_prior/pose_features.cpp marionette/pose_prior/pose_prior.cpp
                   marionette/pose_prior/learn_pose_prior.cpp marionette/pose_prior/style_prior.cpp
                   DEPS marionette::retarget marionette::ik fmt::fmt)
# Markerless capture: body landmarks (MediaPipe's 33; other estimators' keypoints mapped onto them) and their
# fitting onto a skeleton.
marionette_library(capture SOURCES marionette/capture/landmarks.cpp marionette/capture/one_euro_filter.cpp
                   marionette/capture/pose_error.cpp marionette/capture/limb_depth.cpp marionette/capture/landmark_fit.cpp
                   marionette/capture/synthetic_landmarks.cpp
                   DEPS marionette::pose_prior marionette::retarget marionette::ik fmt::fmt)

find_package(nlohmann_json 3 REQUIRED)
# TensorFlow Lite models (nn/tflite.fbs, a subset of TFLite's schema) read by FlatBuffers code generated into the
# build folder; XNNPACK and pthreadpool (Debian's libxnnpack-dev, libpthreadpool-dev) run them.
find_package(FlatBuffers REQUIRED)
set(MARIONETTE_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(tflite_schema ${CMAKE_CURRENT_SOURCE_DIR}/marionette/nn/tflite.fbs)
set(tflite_header ${MARIONETTE_GENERATED_DIR}/marionette/nn/tflite_generated.h)
add_custom_command(OUTPUT ${tflite_header}
                   COMMAND flatbuffers::flatc --cpp --gen-object-api --scoped-enums -o ${MARIONETTE_GENERATED_DIR}/marionette/nn
                           ${tflite_schema}
                   DEPENDS ${tflite_schema} flatbuffers::flatc
                   COMMENT "flatc: tflite.fbs")
find_library(XNNPACK_LIBRARY XNNPACK REQUIRED)
find_library(PTHREADPOOL_LIBRARY pthreadpool REQUIRED)
marionette_library(nn SOURCES marionette/nn/model.cpp marionette/nn/reference.cpp marionette/nn/tflite_reader.cpp
                   marionette/nn/xnnpack_runtime.cpp ${tflite_header}
                   DEPS fmt::fmt flatbuffers::flatbuffers ${XNNPACK_LIBRARY} ${PTHREADPOOL_LIBRARY})
target_include_directories(marionette_nn SYSTEM PUBLIC ${MARIONETTE_GENERATED_DIR})
# The .mmdb payload's FlatBuffers code, generated into the build folder as
# "marionette/io/motion_database_generated.h", with the object API (tests build payloads that break one rule
# with it). A SYSTEM include: generated code is not held to our warnings.
set(mmdb_schema ${CMAKE_CURRENT_SOURCE_DIR}/marionette/io/motion_database.fbs)
set(mmdb_header ${MARIONETTE_GENERATED_DIR}/marionette/io/motion_database_generated.h)
add_custom_command(OUTPUT ${mmdb_header}
                   COMMAND flatbuffers::flatc --cpp --gen-object-api -o ${MARIONETTE_GENERATED_DIR}/marionette/io
                           ${mmdb_schema}
                   DEPENDS ${mmdb_schema} flatbuffers::flatc
                   COMMENT "flatc: motion_database.fbs")
marionette_library(io SOURCES marionette/io/text_cursor.cpp marionette/io/file.cpp marionette/io/json_input.cpp
                   marionette/io/imported_mesh.cpp marionette/io/joint_limits_file.cpp
                   marionette/io/humanoid_map_file.cpp marionette/io/unique_names.cpp marionette/io/child_process.cpp
                   marionette/io/match_script_file.cpp marionette/io/motion_database_file.cpp
                   marionette/io/pose_prior_file.cpp marionette/io/keypoints_file.cpp ${mmdb_header}
                   DEPS marionette::skinning marionette::ik marionette::retarget marionette::motion_matching marionette::pose_prior
                        marionette::capture fmt::fmt
                        nlohmann_json::nlohmann_json flatbuffers::flatbuffers)
target_include_directories(marionette_io SYSTEM PUBLIC ${MARIONETTE_GENERATED_DIR})
marionette_library(bvh SOURCES marionette/bvh/bvh_motion.cpp marionette/bvh/bvh_motion_sse41.cpp
                   marionette/bvh/bvh_motion_avx2.cpp marionette/bvh/bvh_motion_avx512.cpp
                   marionette/bvh/bvh_reader.cpp marionette/bvh/bvh_writer.cpp marionette/bvh/bvh_export.cpp
                   DEPS marionette::io marionette::animation marionette::platform)
# The SSE4.1, AVX2 and AVX-512 row parsers; bvh_motion.cpp calls each only where the CPU has its instructions.
set_source_files_properties(marionette/bvh/bvh_motion_sse41.cpp PROPERTIES COMPILE_OPTIONS "-msse4.1;-mpopcnt")
set_source_files_properties(marionette/bvh/bvh_motion_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mbmi;-mpopcnt")
set_source_files_properties(marionette/bvh/bvh_motion_avx512.cpp PROPERTIES COMPILE_OPTIONS
                            "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-mavx512cd;-mavx512vbmi;-mavx512vbmi2;-mpopcnt")
# The course format's skin: OBJ + weights + names beside a BVH skeleton.
marionette_library(course SOURCES marionette/course/course_reader.cpp DEPS marionette::io marionette::skeleton)
# glTF 2.0 through tinygltf (its implementation compiled once, in gltf_tinygltf.cpp) and draco, for
# KHR_draco_mesh_compression: the only library that links them.
find_package(draco REQUIRED)
marionette_library(gltf SOURCES marionette/gltf/gltf_reader.cpp marionette/gltf/gltf_accessor.cpp
                   marionette/gltf/gltf_document.cpp marionette/gltf/gltf_draco.cpp marionette/gltf/gltf_tinygltf.cpp
                   marionette/gltf/gltf_writer.cpp
                   DEPS marionette::io marionette::animation)
target_link_libraries(marionette_gltf PRIVATE draco::draco nlohmann_json::nlohmann_json)
# FBX and COLLADA through assimp: the only library that links it.
find_package(assimp REQUIRED)
marionette_library(assimp SOURCES marionette/assimp/assimp_reader.cpp marionette/assimp/assimp_scene_wire.cpp DEPS marionette::io marionette::animation)
target_link_libraries(marionette_assimp PRIVATE assimp::assimp)

# Media: video through FFmpeg's libavformat, libavcodec and libswscale; JPEG, PNG and BMP through stb (Debian's
# libstb holds the implementations of stb_image and stb_image_write, so nothing here defines them).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
marionette_library(media SOURCES marionette/media/image_file.cpp marionette/media/video_reader.cpp
                   marionette/media/frame_source.cpp marionette/media/drawing.cpp
                   DEPS marionette::io fmt::fmt)
target_link_libraries(marionette_media PRIVATE PkgConfig::LIBAV PkgConfig::STB)
# MediaPipe Pose: the person detector, the landmark model on the rotated crop, tracking between frames.
marionette_library(pose_estimation SOURCES marionette/pose_estimation/pose_detector.cpp
                   marionette/pose_estimation/pose_landmarker.cpp marionette/pose_estimation/image_crop.cpp
                   marionette/pose_estimation/pose_estimator.cpp marionette/pose_estimation/model_file.cpp
                   DEPS marionette::nn marionette::capture marionette::media Eigen3::Eigen fmt::fmt)

marionette_library(character SOURCES marionette/character/character.cpp marionette/character/builtin.cpp
                   marionette/character/builtin_skin.cpp
                   DEPS marionette::bvh marionette::course marionette::gltf marionette::assimp)
marionette_library(playback SOURCES marionette/playback/animated_character.cpp DEPS marionette::character)
marionette_library(project SOURCES marionette/project/project.cpp marionette/project/document.cpp
                   marionette/project/clip_file.cpp
                   DEPS marionette::character)
target_link_libraries(marionette_project PRIVATE nlohmann_json::nlohmann_json)

# Drawing: OpenGL 3.3 core through libepoxy (GLX or EGL), windowless contexts, PNG; then the GLFW + Dear ImGui
# app. Imported targets' headers (imgui, stb) are SYSTEM includes.
find_package(glfw3 3.3 REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
marionette_library(render SOURCES marionette/render/gl.cpp marionette/render/context.cpp
                   marionette/render/camera.cpp marionette/render/shaders.cpp marionette/render/renderer.cpp
                   marionette/render/offscreen.cpp marionette/render/timers.cpp
                   DEPS marionette::playback marionette::io marionette::media PkgConfig::EPOXY PkgConfig::STB glfw)
marionette_library(app SOURCES app/app.cpp app/controls.cpp app/files.cpp app/gui.cpp app/ik_tool.cpp app/timeline.cpp
                   app/play_mode.cpp app/retarget_panel.cpp app/capture_panel.cpp
                   DEPS marionette::render marionette::project marionette::ik marionette::motion_matching marionette::pose_prior
                        marionette::capture marionette::pose_estimation marionette::media
                        PkgConfig::IMGUI glfw
                        nlohmann_json::nlohmann_json)

add_subdirectory(cli)
