#pragma once
// Real photos and videos from Debian's opencv-doc (messi5.jpg, vtest.avi), found through MARIONETTE_MEDIA_DIR.
// Tests that need them call MARIONETTE_REQUIRE_MEDIA(): a skip with a message where they are absent, a
// failure when CI=true, where they must be present.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "support/shared_data.hpp"

namespace marionette::testing {

inline std::filesystem::path media_dir() { return MARIONETTE_MEDIA_DIR; }
inline std::filesystem::path media(const std::string& name) { return media_dir() / name; }

}  // namespace marionette::testing

#define MARIONETTE_REQUIRE_MEDIA()                                                                                  \
  do {                                                                                                              \
    if (!std::filesystem::is_regular_file(::marionette::testing::media("vtest.avi")) ||                             \
        !std::filesystem::is_regular_file(::marionette::testing::media("messi5.jpg"))) {                            \
      if (::marionette::testing::running_in_ci())                                                                   \
        FAIL() << "media missing at " << ::marionette::testing::media_dir() << " (set -DMARIONETTE_MEDIA_DIR=...)"; \
      GTEST_SKIP() << "messi5.jpg and vtest.avi not found at " << ::marionette::testing::media_dir()                \
                   << " (Debian's opencv-doc); set -DMARIONETTE_MEDIA_DIR to run these tests";                      \
    }                                                                                                               \
  } while (0)
