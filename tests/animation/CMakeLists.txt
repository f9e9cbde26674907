marionette_test(animation_test SOURCES channel_animation_test.cpp track_animation_test.cpp keys_test.cpp
                retarget_test.cpp pose_keys_animation_test.cpp bake_test.cpp DEPS marionette::animation)
