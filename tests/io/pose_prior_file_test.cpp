#include "marionette/io/pose_prior_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "marionette/character/builtin.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/pose_prior/learn_pose_prior.hpp"

namespace marionette {
namespace {

PosePrior learned(PoseModelKind kind, GplvmParts parts = GplvmParts::Limbs) {
  const Character c = builtin_character();
  const TrainingClip clips[] = {{"builtin:", &c.skeleton, &c.clips.front()}};
  PosePriorOptions options;
  options.kind = kind;
  options.parts = parts;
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

// A version 1 file (one GPLVM over every feature, no body parts) reads as one part named "body" that scores
// poses as the same model written today.
TEST(PosePriorFile, ReadsVersionOneFiles) {
  const PosePrior whole = learned(PoseModelKind::Gplvm, GplvmParts::Whole);
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(format_pose_prior(whole));
  j["version"] = 1;
  j["layout"].erase("alignment");
  for (auto& joint : j["layout"]["joints"]) {
    joint.erase("part");
    for (const char* mean : {"mean_local", "mean_parent_world", "mean_bone"}) joint.erase(mean);
  }
  nlohmann::ordered_json part = j["gplvm"]["parts"][0];
  part.erase("name");
  part.erase("features");
  j["gplvm"] = part;
  const PosePrior old = parse_pose_prior(j.dump(), "old.json");
  const auto& parts = std::get<GplvmPoseModel>(old.model).parts;
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].name, "body");
  EXPECT_EQ(static_cast<int>(parts[0].features.size()), old.layout.dimensions());
  // Without the reference geometry of version 3, which binds it to other rigs.
  EXPECT_FALSE(old.layout.alignment);
  PosePrior expected = whole;
  expected.layout.alignment.reset();
  for (PoseFeatureJoint& joint : expected.layout.joints) {
    joint.mean_local = joint.reference_local;
    joint.mean_parent_world = joint.reference_parent_world;
    joint.mean_bone.reset();
  }
  EXPECT_EQ(format_pose_prior(old), format_pose_prior(expected));
  for (std::size_t i = 0; i < old.layout.joints.size(); ++i)
    if (old.layout.joints[i].role) {
      EXPECT_EQ(old.layout.joints[i].part, whole.layout.joints[i].part) << i;
    }
}

TEST(PosePriorFile, RefusesBrokenFilesWithTheirPlace) {
  EXPECT_NE(error_of("{\"format\":\n  ]").find("p.json:2:3: expected JSON"), std::string::npos);
  EXPECT_NE(error_of("[1]").find("p.json: $: expected a pose prior object"), std::string::npos);
  nlohmann::json j = nlohmann::json::parse(format_pose_prior(learned(PoseModelKind::Gplvm)));
  nlohmann::json k = j;
  k["version"] = 4;
  EXPECT_NE(error_of(k.dump()).find("version: expected 1 to 3, found 4"), std::string::npos) << error_of(k.dump());
  k = j;
  k["layout"]["joints"][2]["mean_bone"] = {0.0, 0.0, 0.0};
  EXPECT_NE(error_of(k.dump()).find("layout.joints[2].mean_bone: expected a unit vector"), std::string::npos)
      << error_of(k.dump());
  k = j;
  k["layout"]["alignment"]["body_frame"]["up"] = k["layout"]["alignment"]["body_frame"]["left"];
  EXPECT_NE(error_of(k.dump()).find("layout.alignment.body_frame: expected orthonormal left, up and forward"),
            std::string::npos)
      << error_of(k.dump());
  k = j;
  k["layout"].erase("alignment");
  EXPECT_NE(error_of(k.dump()).find("layout: expected a field \"alignment\""), std::string::npos) << error_of(k.dump());
  k = j;
  k["gplvm"]["parts"][1]["outputs"].erase(0);
  EXPECT_NE(error_of(k.dump()).find("gplvm.parts[1].outputs: expected an array of"), std::string::npos)
      << error_of(k.dump());
  k = j;
  k["gplvm"]["parts"][0]["kernel"]["noise_variance"] = -1;
  EXPECT_NE(error_of(k.dump()).find("gplvm.parts[0].kernel.noise_variance: expected a number above 0"),
            std::string::npos);
  // The parts' features partition the layout's.
  k = j;
  k["gplvm"]["parts"][1]["features"][0] = k["gplvm"]["parts"][0]["features"][0];
  EXPECT_NE(error_of(k.dump()).find("gplvm.parts[1].features[0]: expected a feature no part has yet"),
            std::string::npos)
      << error_of(k.dump());
  k = j;
  k["gplvm"]["parts"].erase(3);
  EXPECT_NE(error_of(k.dump()).find("gplvm.parts: expected parts that hold every feature, found none with feature"),
            std::string::npos)
      << error_of(k.dump());
  k = j;
  k["layout"]["joints"][0]["part"] = "wing";
  EXPECT_NE(error_of(k.dump()).find("layout.joints[0].part: expected a body part"), std::string::npos);
  // A version 1 file has no parts: a file of today's with version 1 is refused where the old fields are missing.
  k = j;
  k["version"] = 1;
  EXPECT_NE(error_of(k.dump()).find("gplvm: expected a field \"mean\""), std::string::npos) << error_of(k.dump());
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
