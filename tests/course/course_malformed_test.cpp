// The malformed corpus: each folder of tests/data/course_malformed holds the files of the arm sample
// (tests/data/course/arm) that it replaces and `expected`, the message load_character must give for arm.bvh,
// after the folder: "arm.weights:LINE:COL: expected X, found Y" (bvh_malformed_motion: the BVH reader's).
#include <algorithm>
#include <filesystem>
#include <cctype>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/character/character.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;

fs::path corpus_dir() { return testing::test_data("course_malformed"); }

std::vector<std::string> corpus_cases() {
  std::vector<std::string> names;
  if (!fs::is_directory(corpus_dir())) return names;
  for (const auto& entry : fs::directory_iterator(corpus_dir()))
    if (entry.is_directory()) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The sample with the case's files laid over it, in a folder of its own.
fs::path assemble(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / "course_malformed" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& entry : fs::directory_iterator(testing::test_data("course/arm")))
    fs::copy_file(entry.path(), dir / entry.path().filename());
  for (const auto& entry : fs::directory_iterator(corpus_dir() / name))
    if (entry.path().filename() != "expected")
      fs::copy_file(entry.path(), dir / entry.path().filename(), fs::copy_options::overwrite_existing);
  return dir;
}

// "arm.EXT:LINE:COL: expected X, found Y" (no <regex>: GCC 12 warns inside it at -O2 with sanitizers).
bool has_the_form(const std::string& message) {
  std::size_t p = message.find(':');
  const auto number_then_colon = [&] {
    const std::size_t start = p + 1;
    p = message.find(':', start);
    return p != std::string::npos && p > start &&
           std::all_of(message.begin() + start, message.begin() + p, [](unsigned char c) { return std::isdigit(c); });
  };
  return message.rfind("arm.", 0) == 0 && p != std::string::npos && number_then_colon() && number_then_colon() &&
         message.compare(p, 11, ": expected ") == 0 && message.find(", found ", p) != std::string::npos;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

TEST(CourseMalformedCorpus, EveryCaseHasItsExpectedMessage) {
  EXPECT_GE(corpus_cases().size(), 25u) << corpus_dir();
  for (const std::string& name : corpus_cases()) EXPECT_TRUE(fs::exists(corpus_dir() / name / "expected")) << name;
}

class CourseMalformed : public ::testing::TestWithParam<std::string> {};

TEST_P(CourseMalformed, FailsWithTheExpectedMessage) {
  const fs::path dir = assemble(GetParam());
  std::string message;
  try {
    load_character((dir / "arm.bvh").string());
    ADD_FAILURE() << GetParam() << " loaded without an error";
  } catch (const InputError& e) {
    message = e.what();
  }
  const std::string prefix = dir.string() + "/";
  ASSERT_EQ(message.rfind(prefix, 0), 0u) << message;
  const std::string relative = message.substr(prefix.size());
  EXPECT_TRUE(has_the_form(relative)) << relative;
  EXPECT_EQ(relative, trimmed(read_file(corpus_dir() / GetParam() / "expected")));
}

INSTANTIATE_TEST_SUITE_P(Corpus, CourseMalformed, ::testing::ValuesIn(corpus_cases()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(CourseMalformed);

}  // namespace
}  // namespace marionette
