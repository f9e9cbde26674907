marionette_test(skinning_test SOURCES skinned_mesh_test.cpp dual_quaternion_test.cpp skinning_methods_test.cpp
                skinning_job_test.cpp DEPS marionette::skinning GTest::gmock)
