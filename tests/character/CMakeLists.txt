marionette_test(character_test SOURCES builtin_test.cpp DEPS marionette::character)
