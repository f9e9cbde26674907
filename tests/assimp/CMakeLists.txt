# FBX and COLLADA import. assimp is linked here too: its own scene is the oracle the imported transforms,
# animations and skins are checked against.
find_package(assimp REQUIRED)
marionette_test(assimp_test SOURCES assimp_reader_test.cpp assimp_isolation_test.cpp DEPS marionette::assimp assimp::assimp)
