marionette_test(animation_test SOURCES sampling_test.cpp keyframe_sampling_test.cpp keys_test.cpp retarget_test.cpp
                DEPS marionette::animation)
