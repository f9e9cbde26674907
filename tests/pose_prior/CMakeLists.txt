# Pose priors and style IK: features and their Jacobian, the models' gradients, learning, IK with a prior (on the
# built-in character), and the measured figures on the Bandai styles of ../shared/data.
marionette_test(pose_prior_test SOURCES pose_features_test.cpp pose_prior_test.cpp style_ik_test.cpp
                bandai_prior_test.cpp
                DEPS marionette::pose_prior marionette::character)
