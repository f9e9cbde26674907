#pragma once
// Euler angles in all 12 orders. An order names the axes of R = R(a0, t0) R(a1, t1) R(a2, t2):
// the matrix product in the order written, as BVH lists its rotation channels.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Geometry>

namespace marionette {

enum class Axis : std::uint8_t { X = 0, Y = 1, Z = 2 };

inline Eigen::Vector3d unit_axis(Axis a) { return Eigen::Vector3d::Unit(static_cast<int>(a)); }

struct EulerOrder {
  std::array<Axis, 3> axes{Axis::Z, Axis::Y, Axis::X};

  // "XYZ", "ZYZ", ... (case-insensitive); nullopt for anything that is not one of the 12 orders.
  static std::optional<EulerOrder> parse(std::string_view name);
  std::string name() const;
  // Repeated first and last axis (ZYZ, XYX, ...), as opposed to Tait-Bryan (XYZ, ZXY, ...).
  bool is_proper() const { return axes[0] == axes[2]; }
  friend bool operator==(const EulerOrder&, const EulerOrder&) = default;
};

// The 12 orders: 6 Tait-Bryan, then 6 proper Euler.
extern const std::array<EulerOrder, 12> kAllEulerOrders;

// Angles in radians.
Eigen::Matrix3d euler_to_matrix(const Eigen::Vector3d& angles, EulerOrder order);
Eigen::Quaterniond euler_to_quaternion(const Eigen::Vector3d& angles, EulerOrder order);

// Inverse of euler_to_matrix. Tait-Bryan: middle angle in [-pi/2, pi/2], the others in [-pi, pi].
// Proper: middle angle in [0, pi]. At gimbal lock the last angle is 0.
Eigen::Vector3d matrix_to_euler(const Eigen::Matrix3d& rotation, EulerOrder order);
Eigen::Vector3d quaternion_to_euler(const Eigen::Quaterniond& rotation, EulerOrder order);

// The angle equal to `angle` modulo 2 pi that lies nearest to `reference` (radians or degrees by `turn`).
double unwrap_angle(double angle, double reference, double turn);

}  // namespace marionette
