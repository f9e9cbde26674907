# The pose estimator per frame: the detector, each landmark model (crop, inference, decoding) and tracking, on 1
# and 2 threads, on opencv-doc's messi5.jpg (read with stb_image). Models: default_pose_models_dir().
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB_IMAGE REQUIRED IMPORTED_TARGET stb)
marionette_bench(pose_estimation_bench SOURCES pose_estimation_bench.cpp
                 DEPS marionette::pose_estimation marionette::platform PkgConfig::STB_IMAGE)
