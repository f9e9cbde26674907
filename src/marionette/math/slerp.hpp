#pragma once
// Spherical linear interpolation with the arc precomputed, so that sampling calls no trigonometric function:
// for key pairs known in advance (a clip's frames) the angle and 1/sin are computed once at load.
#include <Eigen/Geometry>

namespace marionette {

struct SlerpArc {
  double angle = 0.0;    // angle between the two unit quaternions (half the rotation between them), [0, pi/2]
  double inv_sin = 0.0;  // 1 / sin(angle); 0 where the keys are so close that nlerp is exact in double
};

// sin(x) for x in [0, pi/2] by its Taylor series to x^19: error below 1e-13 there. Two at a time, so that
// slerp evaluates its two sines as one SIMD pair.
inline Eigen::Array2d sin_quarter_turn(const Eigen::Array2d& x) {
  const Eigen::Array2d x2 = x * x;
  Eigen::Array2d p = Eigen::Array2d::Constant(-1.0 / 121645100408832000.0);  // -1/19!
  p = p * x2 + 1.0 / 355687428096000.0;                                      // 1/17!
  p = p * x2 - 1.0 / 1307674368000.0;                                        // 1/15!
  p = p * x2 + 1.0 / 6227020800.0;                                           // 1/13!
  p = p * x2 - 1.0 / 39916800.0;                                             // 1/11!
  p = p * x2 + 1.0 / 362880.0;                                               // 1/9!
  p = p * x2 - 1.0 / 5040.0;                                                 // 1/7!
  p = p * x2 + 1.0 / 120.0;                                                  // 1/5!
  p = p * x2 - 1.0 / 6.0;                                                    // 1/3!
  p = p * x2 + 1.0;
  return x * p;
}

// sin(x) for x in [0, 1/8] by its Taylor series to x^9: the truncation error (below 3e-18) is under rounding.
// Consecutive mocap frames are this close, so most arcs take this shorter form.
inline Eigen::Array2d sin_small(const Eigen::Array2d& x) {
  const Eigen::Array2d x2 = x * x;
  Eigen::Array2d p = Eigen::Array2d::Constant(1.0 / 362880.0);  // 1/9!
  p = p * x2 - 1.0 / 5040.0;                                    // 1/7!
  p = p * x2 + 1.0 / 120.0;                                     // 1/5!
  p = p * x2 - 1.0 / 6.0;                                       // 1/3!
  p = p * x2 + 1.0;
  return x * p;
}

// The arc from a to b, both unit and with a.dot(b) >= 0 (same hemisphere).
SlerpArc slerp_arc(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// slerp(a, b, t) along a precomputed arc: unit result, a at t = 0, b at t = 1.
inline Eigen::Quaterniond slerp(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, const SlerpArc& arc,
                                double t) {
  if (arc.inv_sin == 0.0) return Eigen::Quaterniond(((1.0 - t) * a.coeffs() + t * b.coeffs()).normalized());
  const Eigen::Array2d x = Eigen::Array2d(1.0 - t, t) * arc.angle;
  const Eigen::Array2d w = (arc.angle <= 0.125 ? sin_small(x) : sin_quarter_turn(x)) * arc.inv_sin;
  return Eigen::Quaterniond(w[0] * a.coeffs() + w[1] * b.coeffs());
}

// Shortest-path slerp of any two unit quaternions (flips b into a's hemisphere).
Eigen::Quaterniond slerp_shortest(const Eigen::Quaterniond& a, Eigen::Quaterniond b, double t);

}  // namespace marionette
