marionette_bench(skinning_bench SOURCES skinning_bench.cpp DEPS marionette::skinning)
