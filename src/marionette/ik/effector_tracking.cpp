#include "marionette/ik/effector_tracking.hpp"

#include <memory>
#include <stdexcept>

#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {

bool EffectorTrackingJob::validate() const {
  if (skeleton == nullptr || start == nullptr || output == nullptr || markers.empty()) return false;
  const auto n = static_cast<std::size_t>(skeleton->joint_count());
  for (int m : markers)
    if (m < 0 || static_cast<std::size_t>(m) >= n) return false;
  for (const Pose& p : reference)
    if (p.rotations.size() != n || p.translations.size() != n) return false;
  return start->rotations.size() == n && start->translations.size() == n;
}

bool EffectorTrackingJob::run() const {
  if (!validate()) return false;
  output->assign(reference.size(), *start);
  if (residuals != nullptr) residuals->assign(reference.size(), {});
  std::vector<Transform> model(static_cast<std::size_t>(skeleton->joint_count()));
  std::vector<IkEffector> effectors(markers.size());
  const auto workspace = std::make_unique<IkWorkspace>();
  const Pose* from = start;
  for (std::size_t f = 0; f < reference.size(); ++f) {
    LocalToModelJob{skeleton, &reference[f], Transform::Identity(), model}.run();
    for (std::size_t m = 0; m < markers.size(); ++m)
      effectors[m] = {markers[m], model[static_cast<std::size_t>(markers[m])].translation(), 1.0};
    IkSolveJob job;
    job.skeleton = skeleton;
    job.layout = layout;
    job.start = from;
    job.effectors = effectors;
    job.prior = prior;
    job.prior_weight = prior_weight;
    job.options = options;
    job.options.solve_root_translation = true;
    job.workspace = workspace.get();
    job.output = &(*output)[f];
    const IkResult result = job.run();
    if (!result.valid) return false;
    if (residuals != nullptr) (*residuals)[f] = result.residuals;
    from = &(*output)[f];
  }
  return true;
}

std::vector<int> joint_subtree(const Skeleton& skeleton, int joint) {
  std::vector<int> out;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    int a = j;
    while (a >= 0 && a != joint) a = skeleton.joint(a).parent;
    if (a == joint) out.push_back(j);
  }
  return out;
}

double mean_joint_position_error(const Skeleton& skeleton, std::span<const Pose> a, std::span<const Pose> b,
                                 std::span<const int> joints) {
  const auto n = static_cast<std::size_t>(skeleton.joint_count());
  for (int j : joints)
    if (j < 0 || static_cast<std::size_t>(j) >= n)
      throw std::invalid_argument("mean_joint_position_error: a joint out of range");
  std::vector<Transform> ma(n), mb(n);
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t f = 0; f < a.size() && f < b.size(); ++f) {
    LocalToModelJob{&skeleton, &a[f], Transform::Identity(), ma}.run();
    LocalToModelJob{&skeleton, &b[f], Transform::Identity(), mb}.run();
    const auto add = [&](std::size_t j) { sum += (ma[j].translation() - mb[j].translation()).norm(); };
    if (joints.empty())
      for (std::size_t j = 0; j < n; ++j) add(j);
    for (int j : joints) add(static_cast<std::size_t>(j));
    count += joints.empty() ? n : joints.size();
  }
  return count == 0 ? 0.0 : sum / static_cast<double>(count);
}

}  // namespace marionette
