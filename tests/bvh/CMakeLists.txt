marionette_test(bvh_test
  SOURCES bvh_reader_test.cpp bvh_malformed_test.cpp bvh_writer_test.cpp bvh_shared_data_test.cpp
          bvh_motion_test.cpp allocation_tracker.cpp
  DEPS marionette::bvh)

# assimp only here: an independent BVH importer to compare world positions with.
find_package(assimp QUIET)
if(assimp_FOUND)
  marionette_test(bvh_assimp_test SOURCES bvh_assimp_crosscheck_test.cpp DEPS marionette::bvh assimp::assimp)
else()
  message(STATUS "assimp not found: bvh_assimp_test (BVH cross-check against assimp) is not built")
endif()
