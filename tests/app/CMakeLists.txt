# xdnd_drop: a real XDND drag source, to drop files on the app's window (xdotool cannot drag files).
find_package(X11 REQUIRED)
add_executable(xdnd_drop xdnd_drop.cpp)
target_link_libraries(xdnd_drop PRIVATE X11::X11 marionette_warnings)

find_package(nlohmann_json 3 REQUIRED)
marionette_test(app_test OPENGL SOURCES app_test.cpp DEPS marionette_render_test_support marionette::project nlohmann_json::nlohmann_json)
target_compile_definitions(app_test PRIVATE MARIONETTE_XDND_DROP="$<TARGET_FILE:xdnd_drop>")
add_dependencies(app_test marionette xdnd_drop)
# The IK tool and the timeline, driven without a window.
marionette_test(ik_tool_test SOURCES ik_tool_test.cpp DEPS marionette::app)
marionette_test(timeline_test SOURCES timeline_test.cpp DEPS marionette::app)
# Play mode driven without a window: the stick follows the camera for every character shown.
marionette_test(play_mode_test SOURCES play_mode_test.cpp DEPS marionette::app)
# The Retarget panel driven without a window: a clip file played on the character live, a role changed, the preset saved.
marionette_test(retarget_panel_test SOURCES retarget_panel_test.cpp DEPS marionette::app)
# The Capture panel without a window: a photo captured on the worker thread onto the timeline.
marionette_test(capture_panel_test SOURCES capture_panel_test.cpp DEPS marionette::app)
