# FBX and COLLADA import, clips onto characters by joint name, and the helpers they use. assimp is linked here
# too: its own scene is the oracle the imported transforms, animations and skins are checked against.
find_package(assimp REQUIRED)
marionette_test(assimp_test
  SOURCES assimp_reader_test.cpp clip_file_test.cpp decompose_test.cpp retarget_test.cpp assimp_isolation_test.cpp
  DEPS marionette::character marionette::assimp_import marionette::skinning assimp::assimp)
