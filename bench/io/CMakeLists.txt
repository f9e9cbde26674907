find_package(assimp REQUIRED)
marionette_bench(io_bench SOURCES bvh_parse_bench.cpp DEPS marionette::io assimp::assimp)
