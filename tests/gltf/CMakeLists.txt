find_package(nlohmann_json 3 REQUIRED)
marionette_test(gltf_test
  SOURCES gltf_reader_test.cpp gltf_features_test.cpp gltf_malformed_test.cpp gltf_writer_test.cpp gltf_cli_test.cpp
          gltf_hostile_test.cpp
  DEPS marionette::gltf marionette::playback nlohmann_json::nlohmann_json)
add_dependencies(gltf_test marionette)

# assimp only here: an independent glTF importer to compare joint transforms and bind-pose meshes with.
find_package(assimp QUIET)
if(assimp_FOUND)
  marionette_test(gltf_assimp_test SOURCES gltf_assimp_test.cpp DEPS marionette::gltf assimp::assimp)
else()
  message(STATUS "assimp not found: gltf_assimp_test (glTF cross-check against assimp) is not built")
endif()
