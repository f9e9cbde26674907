#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

// The whole file; InputError when it cannot be read or is larger than max_bytes.
std::string read_file(const std::filesystem::path& path, std::size_t max_bytes = std::size_t{1} << 30);

// The bytes of a regular file of exactly `size` bytes, for files that another file names (a glTF buffer):
// InputError, naming only `path`, for a folder, FIFO or device (checked on the open descriptor, before any
// read, and never blocking), or a file of another size.
std::vector<unsigned char> read_regular_file(const std::filesystem::path& path, std::size_t size);

// Writes `content` to a temporary file in the same folder, then renames it over `path`, so a failed write
// never leaves a truncated file. Throws OutputError naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// The path's extension in lower case (".fbx" for "walk.FBX"): how every reader here tells file kinds apart.
std::string lowercase_extension(const std::filesystem::path& path);

// Where Marionette keeps its settings: $XDG_CONFIG_HOME/marionette, else ~/.config/marionette; empty when
// neither variable is set.
std::filesystem::path user_config_folder();

}  // namespace marionette
