marionette_test(playback_test SOURCES animated_character_test.cpp DEPS marionette::playback)
