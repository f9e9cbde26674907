find_package(hwy REQUIRED)
marionette_test(platform_test SOURCES simd_target_test.cpp DEPS marionette::platform hwy::hwy)
