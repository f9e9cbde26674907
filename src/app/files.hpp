#pragma once
// The recent-files list, kept in $XDG_CONFIG_HOME/marionette/recent (or ~/.config/...), and folder listings
// for the file browser.
#include <filesystem>
#include <string>
#include <vector>

namespace marionette::app {

inline constexpr std::size_t kRecentCount = 10;

std::vector<std::string> load_recent_files();
// Puts `file` first (removing it further down) and saves the list; a list that cannot be saved stays in memory.
void remember_file(std::vector<std::string>& recent, const std::string& file);

struct FolderEntry {
  std::string name;
  bool is_folder = false;
};
// Folders first, then files, each by name; hidden entries left out. Empty when the folder cannot be read.
std::vector<FolderEntry> list_folder(const std::filesystem::path& folder);

}  // namespace marionette::app
