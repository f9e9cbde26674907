marionette_test(math_test SOURCES euler_test.cpp slerp_test.cpp decompose_test.cpp DEPS marionette::math)
