find_package(nlohmann_json 3 REQUIRED)
marionette_test(cli_test SOURCES cli_test.cpp simd_cli_test.cpp hostile_input_test.cpp retarget_cli_test.cpp match_cli_test.cpp prior_cli_test.cpp capture_cli_test.cpp DEPS marionette::bvh nlohmann_json::nlohmann_json)
add_dependencies(cli_test marionette)
# `marionette bake` and animation projects, with the child-process helpers the render tests use.
marionette_test(bake_test SOURCES bake_test.cpp DEPS marionette::project marionette_render_test_support)
add_dependencies(bake_test marionette)
