find_package(nlohmann_json 3 REQUIRED)
marionette_test(cli_test SOURCES cli_test.cpp DEPS marionette::io nlohmann_json::nlohmann_json)
add_dependencies(cli_test marionette)
