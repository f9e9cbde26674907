#pragma once
// MediaPipe Pose's models, fetched by scripts/fetch_models.sh into a cache outside the clone (never into the
// repository). Tests that need them call MARIONETTE_REQUIRE_MODELS(): a skip with a message where they are
// absent, a failure when CI=true.
#include <filesystem>
#include <string>

#include "support/sanitizer.hpp"
#include "support/shared_data.hpp"

namespace marionette::testing {

inline std::filesystem::path models_dir() { return MARIONETTE_MODELS_DIR; }
inline std::filesystem::path model_file(const std::string& name) { return models_dir() / name; }

}  // namespace marionette::testing

#define MARIONETTE_REQUIRE_MODELS()                                                                  \
  do {                                                                                               \
    if (!std::filesystem::exists(::marionette::testing::model_file("pose_detection.tflite"))) {      \
      if (::marionette::testing::running_in_ci())                                                    \
        FAIL() << "MediaPipe Pose's models missing at " << ::marionette::testing::models_dir()       \
               << " (run scripts/fetch_models.sh or set -DMARIONETTE_MODELS_DIR=...)";               \
      GTEST_SKIP() << "MediaPipe Pose's models not found at " << ::marionette::testing::models_dir() \
                   << "; run scripts/fetch_models.sh to run these tests";                            \
    }                                                                                                \
  } while (0)
