# The format-independent pieces; the joint-limits files are read on the built-in character's skeleton.
marionette_test(io_test SOURCES number_test.cpp text_cursor_test.cpp json_input_test.cpp joint_limits_file_test.cpp humanoid_map_file_test.cpp
                file_test.cpp unique_names_test.cpp child_process_test.cpp match_script_file_test.cpp
                motion_database_file_test.cpp pose_prior_file_test.cpp keypoints_file_test.cpp
                DEPS marionette::io marionette::character marionette::motion_matching marionette::pose_prior)
