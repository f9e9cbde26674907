marionette_bench(retarget_bench SOURCES retarget_bench.cpp DEPS marionette::retarget marionette::character)
