marionette_test(course_test SOURCES course_reader_test.cpp course_malformed_test.cpp course_character_test.cpp
                DEPS marionette::character)
