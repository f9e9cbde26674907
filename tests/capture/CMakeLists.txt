# Markerless capture's fitting: the One Euro filter, the pose error measures, and landmarks fitted onto the
# built-in character (synthetic landmarks of known poses, and mocap of ../shared/data retargeted onto it).
marionette_test(capture_test SOURCES one_euro_filter_test.cpp pose_error_test.cpp landmark_fit_test.cpp
                synthetic_evaluation_test.cpp limb_depth_test.cpp landmarks_test.cpp
                DEPS marionette::capture marionette::character)
