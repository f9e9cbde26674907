marionette_test(cli_test SOURCES cli_test.cpp DEPS marionette::io)
add_dependencies(cli_test marionette)
