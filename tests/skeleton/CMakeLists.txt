marionette_test(skeleton_test SOURCES skeleton_test.cpp local_to_model_test.cpp normalization_test.cpp
                DEPS marionette::skeleton)
