find_package(nlohmann_json 3 REQUIRED)
add_executable(marionette main.cpp common.cpp info.cpp pose.cpp convert.cpp bench.cpp skin.cpp
               view.cpp render.cpp ik.cpp bake.cpp retarget.cpp match.cpp prior.cpp capture.cpp)
target_link_libraries(marionette PRIVATE marionette::project marionette::playback marionette::ik marionette::retarget marionette::motion_matching marionette::pose_prior marionette::capture marionette::pose_estimation marionette::media marionette::app
                      CLI11::CLI11 nlohmann_json::nlohmann_json marionette_warnings)
# build/<preset>/marionette
set_target_properties(marionette PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
