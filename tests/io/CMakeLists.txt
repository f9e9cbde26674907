marionette_test(io_test
  SOURCES bvh_reader_test.cpp bvh_malformed_test.cpp bvh_writer_test.cpp bvh_shared_data_test.cpp
          number_test.cpp bvh_motion_test.cpp text_cursor_test.cpp allocation_tracker.cpp
          file_test.cpp unique_names_test.cpp child_process_test.cpp
  DEPS marionette::io)

# assimp only here: an independent BVH importer to compare world positions with.
find_package(assimp QUIET)
if(assimp_FOUND)
  marionette_test(io_assimp_test SOURCES bvh_assimp_crosscheck_test.cpp DEPS marionette::io assimp::assimp)
else()
  message(STATUS "assimp not found: io_assimp_test (BVH cross-check against assimp) is not built")
endif()
