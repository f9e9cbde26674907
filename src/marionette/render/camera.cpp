#include "marionette/render/camera.hpp"

#include <algorithm>
#include <cmath>

#include "marionette/math/transform.hpp"

namespace marionette {

Eigen::Vector3f OrbitCamera::eye() const {
  const Eigen::Vector3f back(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
  return target + distance * back;
}

Eigen::Matrix4f OrbitCamera::view() const {
  const Eigen::Vector3f e = eye();
  const Eigen::Vector3f f = (target - e).normalized();
  const Eigen::Vector3f s = f.cross(Eigen::Vector3f::UnitY()).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

Eigen::Matrix4f OrbitCamera::projection(float aspect) const {
  const float near_plane = distance * 0.01f, far_plane = distance * 100.0f;
  const float f = 1.0f / std::tan(fov_y / 2);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_plane + near_plane) / (near_plane - far_plane);
  m(2, 3) = 2 * far_plane * near_plane / (near_plane - far_plane);
  m(3, 2) = -1.0f;
  return m;
}

void OrbitCamera::orbit(float yaw_delta, float pitch_delta) {
  constexpr float kLimit = 1.55f;  // short of straight up or down, where the view's up vector degenerates
  yaw = std::remainder(yaw + yaw_delta, static_cast<float>(2 * kPi));
  pitch = std::clamp(pitch + pitch_delta, -kLimit, kLimit);
}

void OrbitCamera::dolly(float factor) { distance = std::clamp(distance * factor, 1e-4f, 1e6f); }

void OrbitCamera::frame(const Eigen::AlignedBox3f& box, float aspect) {
  yaw = 0.5f;
  pitch = 0.25f;
  target = box.center();
  // The bounding sphere fits the narrower of the two fields of view, with a margin.
  const float radius = std::max(box.diagonal().norm() / 2, 1e-3f);
  const float half_fov = std::min(fov_y, 2 * std::atan(std::tan(fov_y / 2) * aspect)) / 2;
  distance = 1.1f * radius / std::sin(half_fov);
}

}  // namespace marionette
