# Images, videos, frame sources and drawing.
marionette_test(media_test SOURCES image_file_test.cpp video_reader_test.cpp frame_source_test.cpp drawing_test.cpp
                DEPS marionette::media)
