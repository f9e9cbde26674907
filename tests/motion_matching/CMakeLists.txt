# Motion matching: databases (on the built-in walk, and on Bandai clips of ../shared/data), mirroring, search.
marionette_test(motion_matching_test SOURCES motion_database_test.cpp mirror_test.cpp motion_search_test.cpp
                matching_character_test.cpp
                DEPS marionette::motion_matching marionette::character)
