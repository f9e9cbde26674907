marionette_test(ik_test SOURCES ik_solve_job_test.cpp joint_limits_test.cpp two_bone_ik_test.cpp allocation_counter.cpp
                DEPS marionette::ik marionette::character)
find_package(nlohmann_json 3 REQUIRED)
marionette_test(ik_cli_test SOURCES ik_cli_test.cpp DEPS marionette::bvh nlohmann_json::nlohmann_json)
add_dependencies(ik_cli_test marionette)
