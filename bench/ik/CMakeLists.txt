marionette_bench(ik_bench SOURCES ik_bench.cpp DEPS marionette::ik marionette::character)
