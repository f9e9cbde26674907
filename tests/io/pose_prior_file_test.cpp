#include "marionette/io/pose_prior_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "marionette/character/builtin.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/pose_prior/learn_pose_prior.hpp"

namespace marionette {
namespace {

PosePrior learned(PoseModelKind kind) {
  const Character c = builtin_character();
  const TrainingClip clips[] = {{"builtin:", &c.skeleton, &c.clips.front()}};
  PosePriorOptions options;
  options.kind = kind;
  options.latent = 2;
  options.active = 20;
  options.iterations = 10;
  options.style = "walk\xff";  // any bytes survive
  return learn_pose_prior_from_clips(clips, options);
}

std::string error_of(const std::string& text) {
  try {
    parse_pose_prior(text, "p.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(PosePriorFile, RoundTripsExactly) {
  for (PoseModelKind kind : {PoseModelKind::Pca, PoseModelKind::Gplvm}) {
    const PosePrior prior = learned(kind);
    const std::string text = format_pose_prior(prior);
    const PosePrior back = parse_pose_prior(text, "p.json");
    EXPECT_EQ(format_pose_prior(back), text);
    EXPECT_EQ(back.style, prior.style);
    EXPECT_EQ(back.layout.joints.size(), prior.layout.joints.size());
    EXPECT_STREQ(back.kind(), prior.kind());
  }
}

TEST(PosePriorFile, RefusesBrokenFilesWithTheirPlace) {
  EXPECT_NE(error_of("{\"format\":\n  ]").find("p.json:2:3: expected JSON"), std::string::npos);
  EXPECT_NE(error_of("[1]").find("p.json: $: expected a pose prior object"), std::string::npos);
  nlohmann::json j = nlohmann::json::parse(format_pose_prior(learned(PoseModelKind::Gplvm)));
  nlohmann::json k = j;
  k["version"] = 2;
  EXPECT_NE(error_of(k.dump()).find("version: expected 1, found 2"), std::string::npos) << error_of(k.dump());
  k = j;
  k["gplvm"]["outputs"].erase(0);
  EXPECT_NE(error_of(k.dump()).find("gplvm.outputs: expected an array of"), std::string::npos) << error_of(k.dump());
  k = j;
  k["gplvm"]["kernel"]["noise_variance"] = -1;
  EXPECT_NE(error_of(k.dump()).find("gplvm.kernel.noise_variance: expected a number above 0"), std::string::npos);
  k = j;
  k["layout"]["joints"][0]["role"] = "tail";
  EXPECT_NE(error_of(k.dump()).find("layout.joints[0].role: expected a humanoid role"), std::string::npos);
  k = j;
  k["model"] = "vae";
  EXPECT_NE(error_of(k.dump()).find("model: expected \"pca\" or \"gplvm\""), std::string::npos);
  nlohmann::json p = nlohmann::json::parse(format_pose_prior(learned(PoseModelKind::Pca)));
  p["pca"]["components"][0][0] = 5.0;
  EXPECT_NE(error_of(p.dump()).find("pca.components: expected orthonormal directions"), std::string::npos);
}

}  // namespace
}  // namespace marionette
