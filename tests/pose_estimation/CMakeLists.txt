# The pose estimator: SSD anchors, detection decoding and NMS on synthetic tensors, the crop warp on a hand-made
# image, and end to end on opencv-doc's messi5.jpg (read with stb_image here; media/ owns image loading) with
# every model, and tracking over vtest.avi's first frames (MARIONETTE_MODELS_DIR).
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB_IMAGE REQUIRED IMPORTED_TARGET stb)
# vtest.avi's first frames, decoded by FFmpeg in the test (video_frames.hpp) until media/'s reader can be used.
pkg_check_modules(TEST_FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
marionette_test(pose_estimation_test SOURCES pose_detector_test.cpp image_crop_test.cpp pose_landmarker_test.cpp
                pose_estimator_test.cpp video_test.cpp
                DEPS marionette::pose_estimation PkgConfig::STB_IMAGE PkgConfig::TEST_FFMPEG)
target_compile_definitions(pose_estimation_test PRIVATE
                           MARIONETTE_OPENCV_DATA="/usr/share/doc/opencv-doc/examples/data")
