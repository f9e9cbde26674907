# Animation projects, open_document, and clips from one file on the character of another by joint name.
marionette_test(project_test SOURCES project_test.cpp clip_file_test.cpp DEPS marionette::project)
