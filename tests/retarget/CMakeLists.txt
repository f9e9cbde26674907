# Humanoid maps and retargeting, on the built-in character and the rigs of ../shared/data.
marionette_test(retarget_test SOURCES humanoid_map_test.cpp retarget_test.cpp every_pair_test.cpp DEPS marionette::retarget marionette::character)
