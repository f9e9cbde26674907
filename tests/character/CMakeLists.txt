# The built-in character; its walk is posed through playback's AnimatedCharacter.
marionette_test(character_test SOURCES builtin_test.cpp DEPS marionette::character marionette::playback)
