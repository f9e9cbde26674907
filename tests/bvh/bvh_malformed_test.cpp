// The malformed corpus: tests/data/bvh_malformed/NAME.bvh must fail with exactly the message in NAME.expected
// ("LINE:COL: expected X, found Y", what follows "FILE:").
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/bvh/bvh.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;

fs::path corpus_dir() { return testing::test_data("bvh_malformed"); }

std::vector<std::string> corpus_names(const std::string& extension) {
  std::vector<std::string> names;
  if (!fs::is_directory(corpus_dir())) return names;
  for (const auto& entry : fs::directory_iterator(corpus_dir()))
    if (entry.path().extension() == extension) names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

// "LINE:COL: expected X, found Y" (std::regex draws false warnings from GCC 12 under the sanitizers).
bool has_message_form(const std::string& m) {
  std::size_t i = 0;
  for (int part = 0; part < 2; ++part) {
    const std::size_t digits = i;
    while (i < m.size() && m[i] >= '0' && m[i] <= '9') ++i;
    if (i == digits || i == m.size() || m[i] != ':') return false;
    ++i;
  }
  const std::size_t found = m.find(", found ");
  return m.compare(i, 10, " expected ") == 0 && found != std::string::npos && found > i + 10 &&
         found + 8 < m.size();
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

TEST(BvhMalformedCorpus, EveryFileHasItsExpectedMessage) {
  const std::vector<std::string> bvh = corpus_names(".bvh");
  const std::vector<std::string> expected = corpus_names(".expected");
  EXPECT_GE(bvh.size(), 45u) << "corpus at " << corpus_dir();
  for (const std::string& name : bvh)
    EXPECT_TRUE(std::binary_search(expected.begin(), expected.end(), name)) << name << ".bvh has no .expected";
  for (const std::string& name : expected)
    EXPECT_TRUE(std::binary_search(bvh.begin(), bvh.end(), name)) << name << ".expected has no .bvh";
}

class BvhMalformed : public ::testing::TestWithParam<std::string> {};

TEST_P(BvhMalformed, FailsWithTheExpectedMessage) {
  const fs::path path = corpus_dir() / (GetParam() + ".bvh");
  const fs::path expected_path = corpus_dir() / (GetParam() + ".expected");
  ASSERT_TRUE(fs::exists(expected_path)) << expected_path;
  const std::string expected = trimmed(read_file(expected_path));
  // Every message has the one form the command line and editors rely on.
  EXPECT_TRUE(has_message_form(expected)) << expected;

  const std::string prefix = path.string() + ":";
  try {
    read_bvh(path);
    ADD_FAILURE() << path << " parsed without an error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    ASSERT_EQ(what.rfind(prefix, 0), 0u) << what;
    EXPECT_EQ(what.substr(prefix.size()), expected);
  }
  // parse_bvh names the file as told.
  try {
    parse_bvh(read_file(path), "x");
    ADD_FAILURE() << "parse_bvh accepted " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "x:" + expected);
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, BvhMalformed, ::testing::ValuesIn(corpus_names(".bvh")),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(BvhMalformed);

}  // namespace
}  // namespace marionette
