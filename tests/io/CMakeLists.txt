marionette_test(io_test SOURCES bvh_reader_test.cpp DEPS marionette::io)
