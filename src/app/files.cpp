#include "app/files.hpp"

#include <algorithm>
#include <sstream>

#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"

namespace marionette::app {
namespace {

std::filesystem::path recent_path() {
  const std::filesystem::path folder = user_config_folder();
  return folder.empty() ? folder : folder / "recent";
}

}  // namespace

std::vector<std::string> load_recent_files() {
  std::vector<std::string> out;
  const std::filesystem::path path = recent_path();
  std::error_code error;
  if (path.empty() || !std::filesystem::is_regular_file(path, error)) return out;
  try {
    std::istringstream lines(read_file(path, 1 << 20));
    for (std::string line; std::getline(lines, line) && out.size() < kRecentCount;)
      if (!line.empty()) out.push_back(line);
  } catch (const InputError&) {
    // An unreadable list is an empty one.
  }
  return out;
}

void remember_file(std::vector<std::string>& recent, const std::string& file) {
  std::erase(recent, file);
  recent.insert(recent.begin(), file);
  if (recent.size() > kRecentCount) recent.resize(kRecentCount);
  const std::filesystem::path path = recent_path();
  if (path.empty()) return;
  std::string text;
  for (const std::string& r : recent) text += r + "\n";
  std::error_code error;
  std::filesystem::create_directories(path.parent_path(), error);
  try {
    write_file_atomically(path, text);
  } catch (const OutputError&) {
    // A read-only home keeps the list for this session only.
  }
}

std::vector<FolderEntry> list_folder(const std::filesystem::path& folder) {
  std::vector<FolderEntry> out;
  std::error_code error;
  for (auto it = std::filesystem::directory_iterator(folder, error);
       !error && it != std::filesystem::directory_iterator(); it.increment(error)) {
    std::string name = it->path().filename().string();
    if (name.starts_with(".")) continue;
    out.push_back({std::move(name), it->is_directory(error)});
  }
  std::ranges::sort(out, [](const FolderEntry& a, const FolderEntry& b) {
    return a.is_folder != b.is_folder ? a.is_folder : a.name < b.name;
  });
  return out;
}

}  // namespace marionette::app
