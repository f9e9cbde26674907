marionette_bench(animation_bench SOURCES sampling_fk_bench.cpp DEPS marionette::character)
