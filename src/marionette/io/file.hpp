#pragma once
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

// The whole file; InputError when it cannot be read, is no regular file ("FILE: expected a file, found a
// FIFO"; checked before it is opened, so a FIFO without a writer or a device never blocks or streams) or is
// larger than max_bytes (checked from its size before reading).
std::string read_file(const std::filesystem::path& path, std::size_t max_bytes = std::size_t{1} << 30);

// The bytes of a regular file of exactly `size` bytes, for files that another file names (a glTF buffer):
// InputError, naming only `path`, for a folder, FIFO or device (checked on the open descriptor, before any
// read, and never blocking), or a file of another size.
std::vector<unsigned char> read_regular_file(const std::filesystem::path& path, std::size_t size);

// The checks of read_file short of reading: InputError unless `path` is a regular file this process may open.
void require_readable_file(const std::filesystem::path& path);

// InputError "FILE: expected a file, found a folder" (a FIFO, a device...) where `path` exists and is no
// regular file; nothing where it is one or is missing (its reader then says so).
void refuse_non_regular_file(const std::filesystem::path& path);

// What is at `path` when it is no regular file ("a folder", "a FIFO (named pipe)", "a character device",
// ...); empty for a regular file or nothing at all.
std::string describe_non_regular_file(const std::filesystem::path& path);

// Writes `content` to a temporary file in the same folder, then renames it over `path`, so a failed write
// never leaves a truncated file, and never leaves the temporary file. Throws OutputError naming the path on
// failure, and for a `path` that exists but is no regular file (a device is not replaced by a file). The
// temporary name ".NAME.XXXXXX" is shortened to fit NAME_MAX where NAME is long. A write past RLIMIT_FSIZE
// fails with EFBIG where the program ignores SIGXFSZ (main does).
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// The regular files in `folder` that `wanted` keeps, sorted by path. InputError "FOLDER: cannot list the
// folder: WHY", "FOLDER: expected at most MAX COUNTED, found more" past `max_files` (a listing is bounded like
// any input) and "FOLDER: expected WHAT, found none".
std::vector<std::filesystem::path> list_folder(const std::filesystem::path& folder,
                                               const std::function<bool(const std::filesystem::path&)>& wanted,
                                               std::size_t max_files, std::string_view counted, std::string_view what);

// The path's extension in lower case (".fbx" for "walk.FBX"): how every reader here tells file kinds apart.
std::string lowercase_extension(const std::filesystem::path& path);

// Where Marionette keeps its settings: $XDG_CONFIG_HOME/marionette, else ~/.config/marionette; empty when
// neither variable is set.
std::filesystem::path user_config_folder();
// A file the app keeps for a character, named by `suffix`: "walk.bvh" -> "walk.bvh.limits.json" beside it;
// "builtin:" -> user_config_folder() / "builtin.limits.json" (just the name where there is no such folder).
std::filesystem::path character_settings_path(std::string_view character_source, std::string_view suffix);

}  // namespace marionette
