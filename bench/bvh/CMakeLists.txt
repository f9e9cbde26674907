find_package(assimp REQUIRED)
marionette_bench(bvh_bench SOURCES bvh_parse_bench.cpp DEPS marionette::bvh assimp::assimp)
