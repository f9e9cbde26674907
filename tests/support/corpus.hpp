#pragma once
// The malformed-file corpora of tests/data (bvh_malformed, gltf_malformed, course_malformed): each case is a
// file or folder that loading must reject with an InputError, and beside it the exact message expected.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/io/file.hpp"

namespace marionette::testing {

// A corpus folder and how its cases sit in it.
struct Corpus {
  std::filesystem::path dir;
  // Whether an entry of `dir` is a case (a file by its extension, or a folder).
  std::function<bool(const std::filesystem::directory_entry&)> is_case;
  // Where a case's expected message is.
  std::function<std::filesystem::path(const std::filesystem::path&)> expected_of;

  // The cases, sorted; none where the folder is missing (the count check of expect_complete then fails).
  std::vector<std::filesystem::path> cases() const {
    std::vector<std::filesystem::path> found;
    if (!std::filesystem::is_directory(dir)) return found;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (is_case(entry)) found.push_back(entry.path());
    std::sort(found.begin(), found.end());
    return found;
  }

  // At least `min_cases` cases, each with its expected message, and no .expected file without its case.
  void expect_complete(std::size_t min_cases) const {
    const std::vector<std::filesystem::path> all = cases();
    EXPECT_GE(all.size(), min_cases) << "corpus at " << dir;
    std::vector<std::filesystem::path> expected;
    for (const std::filesystem::path& c : all) {
      expected.push_back(expected_of(c));
      EXPECT_TRUE(std::filesystem::exists(expected.back())) << c << " has no expected message";
    }
    std::sort(expected.begin(), expected.end());
    if (!std::filesystem::is_directory(dir)) return;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() != ".expected") continue;
      EXPECT_TRUE(std::binary_search(expected.begin(), expected.end(), entry.path())) << entry.path() << " has no case";
    }
  }
};

// A case file's expected message, without the line break that ends the file.
inline std::string expected_message(const std::filesystem::path& file) {
  std::string s = read_file(file);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

// "LINE:COL: expected X, found Y", the located form of the text readers' messages after "FILE:" (no
// <regex>: GCC 12 warns inside it at -O2 with the sanitizers).
inline bool has_location_form(std::string_view m) {
  std::size_t i = 0;
  for (int part = 0; part < 2; ++part) {
    const std::size_t digits = i;
    while (i < m.size() && std::isdigit(static_cast<unsigned char>(m[i]))) ++i;
    if (i == digits || i == m.size() || m[i] != ':') return false;
    ++i;
  }
  const std::size_t found = m.find(", found ");
  return m.substr(i).starts_with(" expected ") && found != std::string_view::npos && found > i + 10 &&
         found + 8 < m.size();
}

// A case's name for its test: the file's stem, with the extension where the corpus mixes them.
inline std::string case_name(const std::filesystem::path& path, bool with_extension = false) {
  std::string name = path.stem().string();
  if (with_extension && path.has_extension()) name += "_" + path.extension().string().substr(1);
  return name;
}

}  // namespace marionette::testing
