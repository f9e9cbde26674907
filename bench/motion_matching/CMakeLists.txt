marionette_bench(motion_matching_bench SOURCES motion_matching_bench.cpp
                 DEPS marionette::motion_matching marionette::character)
