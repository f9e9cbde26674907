#pragma once
// Critically damped springs in closed form (exact for any time step), as games use them for character
// trajectories and for inertialization (Holden, "Spring-It-On", 2021). A half-life is the time in which the
// distance to the goal halves.
#include <cmath>

#include <Eigen/Core>

namespace marionette {

inline double spring_decay_rate(double halflife) { return 2.0 * std::log(2.0) / std::max(halflife, 1e-5); }

// A position x with velocity v and acceleration a whose velocity is drawn to `goal_velocity`; advanced by dt.
struct VelocitySpring {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();

  VelocitySpring advanced(const Eigen::Vector3d& goal_velocity, double halflife, double dt) const {
    const double y = spring_decay_rate(halflife);
    const Eigen::Vector3d j0 = velocity - goal_velocity;
    const Eigen::Vector3d j1 = acceleration + j0 * y;
    const double eydt = std::exp(-y * dt);
    VelocitySpring out;
    out.position =
        eydt * ((-j1) / (y * y) + (-j0 - j1 * dt) / y) + j1 / (y * y) + j0 / y + goal_velocity * dt + position;
    out.velocity = eydt * (j0 + j1 * dt) + goal_velocity;
    out.acceleration = eydt * (acceleration - j1 * y * dt);
    return out;
  }
};

// The angle in (-pi, pi] that `angle` is, modulo a turn.
inline double wrapped_angle(double angle) { return std::remainder(angle, 2.0 * 3.14159265358979323846); }

// A heading (radians about +Y) with its rate, drawn to a goal heading by the shortest way round.
struct HeadingSpring {
  double angle = 0.0;
  double rate = 0.0;

  HeadingSpring advanced(double goal, double halflife, double dt) const {
    const double y = spring_decay_rate(halflife);
    const double j0 = wrapped_angle(angle - goal);
    const double j1 = rate + j0 * y;
    const double eydt = std::exp(-y * dt);
    return {goal + eydt * (j0 + j1 * dt), eydt * (rate - j1 * y * dt)};
  }
};

// An offset x with velocity v decaying to zero (inertialization).
template <typename T>
void decay_offset(T& x, T& v, double halflife, double dt) {
  const double y = spring_decay_rate(halflife);
  const T j1 = v + x * y;
  const double eydt = std::exp(-y * dt);
  x = eydt * (x + j1 * dt);
  v = eydt * (v - j1 * y * dt);
}

}  // namespace marionette
