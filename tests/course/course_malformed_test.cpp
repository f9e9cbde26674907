// The malformed corpus: each folder of tests/data/course_malformed holds the files of the arm sample
// (tests/data/course/arm) that it replaces and `expected`, the message load_character must give for arm.bvh,
// after the folder: "arm.weights:LINE:COL: expected X, found Y" (bvh_malformed_motion: the BVH reader's).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "marionette/character/character.hpp"
#include "support/corpus.hpp"
#include "support/shared_data.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;

const testing::Corpus kCorpus = {testing::test_data("course_malformed"),
                                 [](const fs::directory_entry& e) { return e.is_directory(); },
                                 [](const fs::path& p) { return p / "expected"; }};

// The sample with the case's files laid over it, in a folder of its own.
fs::path assemble(const fs::path& corpus_case) {
  const fs::path dir = fs::path(::testing::TempDir()) / "course_malformed" / corpus_case.filename();
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& entry : fs::directory_iterator(testing::test_data("course/arm")))
    fs::copy_file(entry.path(), dir / entry.path().filename());
  for (const auto& entry : fs::directory_iterator(corpus_case))
    if (entry.path().filename() != "expected")
      fs::copy_file(entry.path(), dir / entry.path().filename(), fs::copy_options::overwrite_existing);
  return dir;
}

TEST(CourseMalformedCorpus, EveryCaseHasItsExpectedMessage) { kCorpus.expect_complete(25); }

class CourseMalformed : public ::testing::TestWithParam<fs::path> {};

TEST_P(CourseMalformed, FailsWithTheExpectedMessage) {
  const fs::path dir = assemble(GetParam());
  const std::string message = testing::input_error_of([&] { load_character((dir / "arm.bvh").string()); });
  const std::string prefix = dir.string() + "/";
  ASSERT_EQ(message.rfind(prefix, 0), 0u) << message;
  const std::string relative = message.substr(prefix.size());
  // "arm.EXT:LINE:COL: expected X, found Y"
  const std::size_t colon = relative.find(':');
  EXPECT_TRUE(relative.starts_with("arm.") && colon != std::string::npos &&
              testing::has_location_form(std::string_view(relative).substr(colon + 1)))
      << relative;
  EXPECT_EQ(relative, testing::expected_message(kCorpus.expected_of(GetParam())));
}

INSTANTIATE_TEST_SUITE_P(Corpus, CourseMalformed, ::testing::ValuesIn(kCorpus.cases()),
                         [](const auto& p) { return p.param.filename().string(); });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(CourseMalformed);

}  // namespace
}  // namespace marionette
