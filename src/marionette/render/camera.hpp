#pragma once
// An orbit camera: it looks at a target from a distance, turned by yaw about the vertical and tilted by pitch.
#include <Eigen/Geometry>

namespace marionette {

struct OrbitCamera {
  Eigen::Vector3f target = Eigen::Vector3f::Zero();
  float distance = 5.0f;
  float yaw = 0.0f;    // radians about +y; 0 looks along -z (at a character facing +z, from its front)
  float pitch = 0.0f;  // radians; positive looks down from above
  float fov_y = 0.6f;  // vertical field of view, radians

  Eigen::Vector3f eye() const;
  Eigen::Matrix4f view() const;
  // Near and far planes follow the distance, so any size of scene keeps its depth precision.
  Eigen::Matrix4f projection(float aspect) const;
  Eigen::Matrix4f view_projection(float aspect) const { return projection(aspect) * view(); }

  void orbit(float yaw_delta, float pitch_delta);
  // Moves towards the target (factor < 1) or away from it (factor > 1).
  void dolly(float factor);

  // Points at the centre of `box` from a three-quarter front view, at the distance that shows all of it.
  void frame(const Eigen::AlignedBox3f& box, float aspect);
};

}  // namespace marionette
