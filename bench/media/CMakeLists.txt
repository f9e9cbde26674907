# Decoding: vtest.avi (768x576 MS-MPEG-4, from MARIONETTE_MEDIA_DIR) at its size and scaled, and a 640x480 H.264
# clip that the benchmark encodes from vtest.avi's frames with libavcodec (libx264) when it starts.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BENCH_LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
marionette_bench(media_bench SOURCES media_bench.cpp DEPS marionette::media PkgConfig::BENCH_LIBAV)
target_compile_definitions(media_bench PRIVATE MARIONETTE_MEDIA_DIR="${MARIONETTE_MEDIA_DIR}")
