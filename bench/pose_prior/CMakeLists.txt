# Style IK: one solve (22 joints; hands and feet as effectors) with a PCA or GPLVM prior learned on Bandai
# clips of ../shared/data, and learning itself.
marionette_bench(pose_prior_bench SOURCES pose_prior_bench.cpp DEPS marionette::pose_prior marionette::character)
