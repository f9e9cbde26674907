// The malformed corpus: tests/data/gltf_malformed/NAME.gltf (or .glb) must fail with an InputError whose
// message is "FILE: " and then exactly the text of NAME.expected.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "marionette/gltf/gltf_reader.hpp"
#include "support/corpus.hpp"
#include "support/shared_data.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;

const testing::Corpus kCorpus = {
    testing::test_data("gltf_malformed"),
    [](const fs::directory_entry& e) { return e.path().extension() == ".gltf" || e.path().extension() == ".glb"; },
    [](const fs::path& p) { return fs::path(p).replace_extension(".expected"); }};

TEST(GltfMalformedCorpus, EveryFileHasItsExpectedMessage) { kCorpus.expect_complete(35); }

class GltfMalformed : public ::testing::TestWithParam<fs::path> {};

TEST_P(GltfMalformed, FailsWithTheExpectedMessage) {
  const fs::path& path = GetParam();
  const std::string expected = testing::expected_message(kCorpus.expected_of(path));
  EXPECT_NE(expected.find("expected "), std::string::npos) << expected;
  EXPECT_NE(expected.find(", found "), std::string::npos) << expected;
  EXPECT_EQ(testing::input_error_of([&] { read_gltf(path); }), path.string() + ": " + expected);
}

INSTANTIATE_TEST_SUITE_P(Corpus, GltfMalformed, ::testing::ValuesIn(kCorpus.cases()),
                         [](const auto& p) { return testing::case_name(p.param, true); });

}  // namespace
}  // namespace marionette
