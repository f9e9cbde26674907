# The library, one target per concern; each links only what it stands on.
function(marionette_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(marionette_${name} STATIC ${ARG_SOURCES})
  add_library(marionette::${name} ALIAS marionette_${name})
  target_include_directories(marionette_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(marionette_${name} PUBLIC ${ARG_DEPS} PRIVATE marionette_warnings)
endfunction()

marionette_library(math SOURCES marionette/math/euler.cpp marionette/math/slerp.cpp
                   DEPS Eigen3::Eigen)
marionette_library(skeleton SOURCES marionette/skeleton/skeleton.cpp marionette/skeleton/pose.cpp
                   marionette/skeleton/local_to_model.cpp marionette/skeleton/normalization.cpp
                   DEPS marionette::math fmt::fmt)
marionette_library(animation SOURCES marionette/animation/animation.cpp marionette/animation/sampling.cpp
                   marionette/animation/keyframe_sampling.cpp marionette/animation/clip.cpp
                   DEPS marionette::skeleton)
marionette_library(io SOURCES marionette/io/text_cursor.cpp marionette/io/file.cpp
                   marionette/io/token_index.cpp marionette/io/bvh_reader.cpp marionette/io/bvh_writer.cpp
                   DEPS marionette::animation fmt::fmt)
marionette_library(character SOURCES marionette/character/character.cpp marionette/character/builtin.cpp
                   DEPS marionette::io)

add_subdirectory(cli)
