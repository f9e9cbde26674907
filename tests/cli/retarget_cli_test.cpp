// `marionette info --humanoid` and `marionette retarget`, run as child processes.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "marionette/io/errors.hpp"
#include "support/program.hpp"
#include "support/shared_data.hpp"

namespace marionette {
namespace {

using json = nlohmann::ordered_json;
using testing::Result;

Result run(const std::vector<std::string>& args) { return testing::run_marionette(args); }
std::string data(const std::string& relative) { return testing::shared_data(relative).string(); }

TEST(InfoHumanoid, PrintsTheMapAsTheMapFileWithTheRolesLeftEmpty) {
  const Result r = run({"info", "builtin:", "--humanoid", "--json"});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["roles"]["hips"], "Hips");
  EXPECT_EQ(out["roles"]["spine"], json({"Spine", "Spine1", "Spine2"}));
  EXPECT_EQ(out["roles"]["right_toes"], "RightToeBase");
  EXPECT_TRUE(out["unfilled"].empty());
  EXPECT_TRUE(out["missing_core"].empty());
}

TEST(InfoHumanoid, ANonHumanoidListsWhatIsMissing) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const Result r = run({"info", data("skinned/gltf/Fox/Fox.glb"), "--humanoid"});
  ASSERT_EQ(r.code, exit_code::kDone) << r.err;
  EXPECT_NE(r.out.find("humanoid:   no, missing left_upper_leg, left_lower_leg, right_upper_leg, right_lower_leg"),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace marionette
