# Markerless capture: landmarks fitted onto the built-in character, per frame.
marionette_bench(capture_bench SOURCES capture_bench.cpp DEPS marionette::capture marionette::character)
