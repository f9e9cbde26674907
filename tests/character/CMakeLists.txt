marionette_test(character_test SOURCES builtin_test.cpp project_test.cpp DEPS marionette::character)
