#include "marionette/skeleton/local_to_model.hpp"

#include <stdexcept>

namespace marionette {

bool LocalToModelJob::validate() const {
  if (skeleton == nullptr || pose == nullptr) return false;
  const auto n = static_cast<std::size_t>(skeleton->joint_count());
  return pose->rotations.size() == n && pose->translations.size() == n && output.size() == n &&
         (pose->scales.empty() || pose->scales.size() == n);
}

bool LocalToModelJob::run() const {
  if (!validate()) return false;
  const std::span<const int> parents = skeleton->parents();
  for (std::size_t i = 0; i < parents.size(); ++i) {
    Eigen::Matrix3d rotation = pose->rotations[i].toRotationMatrix();
    if (!pose->scales.empty()) rotation *= pose->scales[i].asDiagonal();
    const int parent = parents[i];
    const Eigen::Matrix<double, 3, 4>& above = (parent < 0 ? root : output[parent]).matrix();
    Eigen::Matrix<double, 3, 4>& world = output[i].matrix();
    const Eigen::Vector3d& t = pose->translations[i];
    // Column by column: each is a combination of the parent's columns.
    for (int c = 0; c < 3; ++c)
      world.col(c) = above.col(0) * rotation(0, c) + above.col(1) * rotation(1, c) + above.col(2) * rotation(2, c);
    world.col(3) = above.col(0) * t.x() + above.col(1) * t.y() + above.col(2) * t.z() + above.col(3);
  }
  return true;
}

void end_site_positions(const Skeleton& skeleton, std::span<const Transform> model, std::span<Eigen::Vector3d> output) {
  const auto sites = skeleton.end_sites();
  if (output.size() != sites.size() || model.size() != static_cast<std::size_t>(skeleton.joint_count()))
    throw std::invalid_argument("end_site_positions: buffer sizes do not match the skeleton");
  for (std::size_t s = 0; s < sites.size(); ++s) output[s] = model[sites[s].parent] * sites[s].offset;
}

}  // namespace marionette
