# The helpers that tests/app shares: child processes, PNG comparison (stb, through marionette::render), a
# windowless OpenGL context.
add_library(marionette_render_test_support INTERFACE)
target_include_directories(marionette_render_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(marionette_render_test_support INTERFACE marionette::render)

find_package(nlohmann_json 3 REQUIRED)
marionette_test(render_test OPENGL SOURCES gpu_skinning_test.cpp offscreen_test.cpp render_command_test.cpp
                DEPS marionette_render_test_support nlohmann_json::nlohmann_json)
add_dependencies(render_test marionette)
