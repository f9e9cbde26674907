#include "marionette/math/euler.hpp"

#include <cctype>
#include <cmath>

namespace marionette {

const std::array<EulerOrder, 12> kAllEulerOrders = {{
    {{Axis::X, Axis::Y, Axis::Z}},
    {{Axis::X, Axis::Z, Axis::Y}},
    {{Axis::Y, Axis::X, Axis::Z}},
    {{Axis::Y, Axis::Z, Axis::X}},
    {{Axis::Z, Axis::X, Axis::Y}},
    {{Axis::Z, Axis::Y, Axis::X}},
    {{Axis::X, Axis::Y, Axis::X}},
    {{Axis::X, Axis::Z, Axis::X}},
    {{Axis::Y, Axis::X, Axis::Y}},
    {{Axis::Y, Axis::Z, Axis::Y}},
    {{Axis::Z, Axis::X, Axis::Z}},
    {{Axis::Z, Axis::Y, Axis::Z}},
}};

std::optional<EulerOrder> EulerOrder::parse(std::string_view name) {
  if (name.size() != 3) return std::nullopt;
  EulerOrder order;
  for (int i = 0; i < 3; ++i) {
    const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(name[i])));
    if (c < 'X' || c > 'Z') return std::nullopt;
    order.axes[i] = static_cast<Axis>(c - 'X');
  }
  if (order.axes[0] == order.axes[1] || order.axes[1] == order.axes[2]) return std::nullopt;
  return order;
}

std::string EulerOrder::name() const {
  std::string s(3, 'X');
  for (int i = 0; i < 3; ++i) s[i] = static_cast<char>('X' + static_cast<int>(axes[i]));
  return s;
}

Eigen::Matrix3d euler_to_matrix(const Eigen::Vector3d& angles, EulerOrder order) {
  return euler_to_quaternion(angles, order).toRotationMatrix();
}

Eigen::Quaterniond euler_to_quaternion(const Eigen::Vector3d& angles, EulerOrder order) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int i = 0; i < 3; ++i) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angles[i], unit_axis(order.axes[i])));
  return q;
}

Eigen::Vector3d matrix_to_euler(const Eigen::Matrix3d& m, EulerOrder order) {
  // Shoemake-style extraction. i is the first axis, j the second, k the third distinct axis;
  // s = +1 when (i, j, k) is a cyclic permutation of (X, Y, Z).
  const int i = static_cast<int>(order.axes[0]);
  const int j = static_cast<int>(order.axes[1]);
  const int k = 3 - i - j;
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  // The middle angle from atan2 of a sine and a cosine: asin or acos near +-1 would lose half the digits.
  constexpr double kLock = 1e-12;
  double a, b, c;
  if (!order.is_proper()) {
    const double cos_b = std::hypot(m(i, i), m(i, j));
    b = std::atan2(s * m(i, k), cos_b);
    if (cos_b > kLock) {
      a = std::atan2(-s * m(j, k), m(k, k));
      c = std::atan2(-s * m(i, j), m(i, i));
    } else {
      a = std::atan2(s * m(k, j), m(j, j));
      c = 0.0;
    }
  } else {
    const double sin_b = std::hypot(m(i, j), m(i, k));
    b = std::atan2(sin_b, m(i, i));
    if (sin_b > kLock) {
      a = std::atan2(m(j, i), -s * m(k, i));
      c = std::atan2(m(i, j), s * m(i, k));
    } else {
      a = std::atan2(s * m(k, j), m(j, j));
      c = 0.0;
    }
  }
  return {a, b, c};
}

Eigen::Vector3d quaternion_to_euler(const Eigen::Quaterniond& q, EulerOrder order) {
  return matrix_to_euler(q.normalized().toRotationMatrix(), order);
}

double unwrap_angle(double angle, double reference, double turn) {
  return angle - turn * std::round((angle - reference) / turn);
}

}  // namespace marionette
