#include "marionette/skeleton/normalization.hpp"

#include <cmath>
#include <vector>

#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {

Eigen::AlignedBox3d skeleton_bounds(const Skeleton& skeleton, std::span<const Transform> model) {
  Eigen::AlignedBox3d box;
  for (const Transform& t : model) box.extend(t.translation());
  std::vector<Eigen::Vector3d> tips(skeleton.end_sites().size());
  end_site_positions(skeleton, model, tips);
  for (const Eigen::Vector3d& p : tips) box.extend(p);
  return box;
}

Transform normalization_transform(const Eigen::AlignedBox3d& bounds) {
  Transform n = Transform::Identity();
  if (bounds.isEmpty()) return n;
  const double longest = bounds.sizes().maxCoeff();
  double scale = 1.0;
  if (longest > 0.0 && std::isfinite(longest)) {
    scale = std::pow(10.0, -std::floor(std::log10(longest)));
    // log10 rounding can put an exact power of ten one decade off.
    if (longest * scale >= 10.0) scale /= 10.0;
    if (longest * scale < 1.0) scale *= 10.0;
  }
  const Eigen::Vector3d centre = bounds.center();
  const Eigen::Vector3d anchor(centre.x(), bounds.min().y(), centre.z());
  n.linear() = Eigen::Matrix3d::Identity() * scale;
  n.translation() = -scale * anchor;
  return n;
}

}  // namespace marionette
