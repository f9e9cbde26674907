// The malformed corpus: tests/data/bvh_malformed/NAME.bvh must fail with exactly the message in NAME.expected
// ("LINE:COL: expected X, found Y", what follows "FILE:").
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "marionette/bvh/bvh.hpp"
#include "marionette/io/file.hpp"
#include "support/corpus.hpp"
#include "support/shared_data.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;

const testing::Corpus kCorpus = {testing::test_data("bvh_malformed"),
                                 [](const fs::directory_entry& e) { return e.path().extension() == ".bvh"; },
                                 [](const fs::path& p) { return fs::path(p).replace_extension(".expected"); }};

TEST(BvhMalformedCorpus, EveryFileHasItsExpectedMessage) { kCorpus.expect_complete(45); }

class BvhMalformed : public ::testing::TestWithParam<fs::path> {};

TEST_P(BvhMalformed, FailsWithTheExpectedMessage) {
  const fs::path& path = GetParam();
  const std::string expected = testing::expected_message(kCorpus.expected_of(path));
  // Every message has the one form the command line and editors rely on.
  EXPECT_TRUE(testing::has_location_form(expected)) << expected;
  EXPECT_EQ(testing::input_error_of([&] { read_bvh(path); }), path.string() + ":" + expected);
  // parse_bvh names the file as told.
  EXPECT_EQ(testing::input_error_of([&] { parse_bvh(read_file(path), "x"); }), "x:" + expected);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BvhMalformed, ::testing::ValuesIn(kCorpus.cases()),
                         [](const auto& p) { return testing::case_name(p.param); });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(BvhMalformed);

}  // namespace
}  // namespace marionette
