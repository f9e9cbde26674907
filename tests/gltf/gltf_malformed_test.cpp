// The malformed corpus: tests/data/gltf_malformed/NAME.gltf (or .glb) must fail with an InputError whose
// message is "FILE: " and then exactly the text of NAME.expected.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "marionette/gltf/gltf_reader.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;

fs::path corpus_dir() { return testing::test_data("gltf_malformed"); }

std::vector<fs::path> corpus_files() {
  std::vector<fs::path> files;
  if (!fs::is_directory(corpus_dir())) return files;
  for (const auto& entry : fs::directory_iterator(corpus_dir()))
    if (entry.path().extension() != ".expected") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

TEST(GltfMalformedCorpus, EveryFileHasItsExpectedMessage) {
  const std::vector<fs::path> files = corpus_files();
  EXPECT_GE(files.size(), 35u) << "corpus at " << corpus_dir();
  for (const fs::path& f : files) EXPECT_TRUE(fs::exists(fs::path(f).replace_extension(".expected"))) << f;
}

class GltfMalformed : public ::testing::TestWithParam<fs::path> {};

TEST_P(GltfMalformed, FailsWithTheExpectedMessage) {
  const fs::path& path = GetParam();
  const std::string expected = trimmed(read_file(fs::path(path).replace_extension(".expected")));
  EXPECT_NE(expected.find("expected "), std::string::npos) << expected;
  EXPECT_NE(expected.find(", found "), std::string::npos) << expected;
  try {
    read_gltf(path);
    ADD_FAILURE() << path << " loaded without an error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": " + expected);
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, GltfMalformed, ::testing::ValuesIn(corpus_files()), [](const auto& test) {
  return test.param.stem().string() + "_" + test.param.extension().string().substr(1);
});

}  // namespace
}  // namespace marionette
