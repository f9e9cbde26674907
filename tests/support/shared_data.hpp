#pragma once
// Real-world test data from ../shared/data (licences vary; never copied into the repository). Tests that
// need it call MARIONETTE_REQUIRE_SHARED_DATA(): a skip with a message where it is absent, a failure when
// CI=true, where it must be present.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace marionette::testing {

inline std::filesystem::path shared_data_dir() { return MARIONETTE_DATA_DIR; }
inline std::filesystem::path shared_data(const std::string& relative) { return shared_data_dir() / relative; }
inline std::filesystem::path test_data(const std::string& relative) {
  return std::filesystem::path(MARIONETTE_TEST_DATA_DIR) / relative;
}
inline bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

}  // namespace marionette::testing

#define MARIONETTE_REQUIRE_SHARED_DATA()                                                           \
  do {                                                                                             \
    if (!std::filesystem::is_directory(::marionette::testing::shared_data_dir())) {                \
      if (::marionette::testing::running_in_ci())                                                  \
        FAIL() << "shared test data missing at " << ::marionette::testing::shared_data_dir()       \
               << " (set -DMARIONETTE_DATA_DIR=...)";                                              \
      GTEST_SKIP() << "shared test data not found at " << ::marionette::testing::shared_data_dir() \
                   << "; set -DMARIONETTE_DATA_DIR to run these tests";                            \
    }                                                                                              \
  } while (0)
