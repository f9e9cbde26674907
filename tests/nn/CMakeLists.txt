# Neural networks: each operator on XNNPACK against the reference code, the .tflite reader's errors, and
# MediaPipe Pose's four models on XNNPACK against the reference run (the models: MARIONETTE_MODELS_DIR).
marionette_test(nn_test SOURCES reference_test.cpp xnnpack_test.cpp tflite_reader_test.cpp pose_models_test.cpp
                DEPS marionette::nn)
