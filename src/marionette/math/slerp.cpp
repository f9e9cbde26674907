#include "marionette/math/slerp.hpp"

#include <cmath>

namespace marionette {

SlerpArc slerp_arc(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  // atan2 of the chord lengths is accurate for tiny and large angles alike, unlike acos(dot).
  const double angle = 2.0 * std::atan2((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
  // Below this angle nlerp differs from slerp by less than angle^3 / 12 ~ 1e-16.
  if (angle < 1e-5) return {angle, 0.0};
  return {angle, 1.0 / std::sin(angle)};
}

Eigen::Quaterniond slerp_shortest(const Eigen::Quaterniond& a, Eigen::Quaterniond b, double t) {
  if (a.dot(b) < 0.0) b.coeffs() = -b.coeffs();
  return slerp(a, b, slerp_arc(a, b), t);
}

}  // namespace marionette
