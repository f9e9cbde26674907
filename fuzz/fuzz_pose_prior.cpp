// parse_pose_prior on arbitrary bytes. InputError is the expected way to fail; anything else (a crash, another
// exception, a sanitizer report) is a bug. What parses must bind (or be refused as singular, the one
// std::invalid_argument the CLI turns into an input error) and give a finite cost at its own mean. Its layout
// must bind to the built-in skeleton (as a prior learned on another rig does) or be refused with
// std::invalid_argument, and give finite features at the rest pose.
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "marionette/character/builtin.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/pose_prior_file.hpp"

#include "fuzz_bug.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace marionette;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  PosePrior prior;
  try {
    prior = parse_pose_prior(text, "fuzz.json");
  } catch (const InputError&) {
    return 0;
  }
  static const Character builtin = builtin_character();
  static const Pose rest = rest_pose(builtin.skeleton);
  static const HumanoidMap map = detect_humanoid_map(builtin.skeleton, rest).map;
  try {
    const PoseFeatureBinding binding = bind_pose_features(prior.layout, builtin.skeleton, rest, &map);
    Eigen::VectorXd features;
    pose_features(binding, rest, features);
    if (!features.allFinite()) fuzz_bug("features that are not finite at the rest pose");
  } catch (const std::invalid_argument&) {
    // A layout without the geometry another rig needs.
  }
  const int d = prior.layout.dimensions();
  if (prior.layout.joints.size() > static_cast<std::size_t>(kMaxPriorJoints)) fuzz_bug("too many joints");
  std::vector<int> present(static_cast<std::size_t>(d));
  std::iota(present.begin(), present.end(), 0);
  // Binding a GPLVM costs M^3 per part by design (the kernel matrix's factorisation): the harness binds small
  // ones only.
  if (const auto* g = std::get_if<GplvmPoseModel>(&prior.model))
    for (const GplvmPart& part : g->parts)
      if (part.latent.rows() > 256) return 0;
  try {
    const BoundPoseModel model(prior, present);
    if (model.dimensions() != d) fuzz_bug("the bound model has other dimensions");
    const Eigen::VectorXd mean = std::holds_alternative<GaussianPoseModel>(prior.model)
                                     ? std::get<GaussianPoseModel>(prior.model).mean
                                     : std::get<GplvmPoseModel>(prior.model).mean(d);
    const Eigen::VectorXd latent = model.start_latent(mean);
    Eigen::VectorXd gradient;
    Eigen::MatrixXd hessian;
    const double cost = model.negative_log_likelihood(mean, latent, &gradient, &hessian);
    if (std::isnan(cost)) fuzz_bug("a NaN cost at the mean");
    if (gradient.size() != d + model.latent_dimensions()) fuzz_bug("a gradient of the wrong size");
    if (model.latent_dimensions() != prior.latent_dimensions()) fuzz_bug("the bound model lost a part");
  } catch (const std::invalid_argument&) {
    // A singular kernel or covariance: refused, as the CLI does.
  }
  return 0;
}
