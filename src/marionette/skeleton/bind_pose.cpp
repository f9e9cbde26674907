#include "marionette/skeleton/bind_pose.hpp"

#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skeleton/pose.hpp"

namespace marionette {

std::vector<Transform> rest_pose_inverse_binds(const Skeleton& skeleton) {
  std::vector<Transform> model(skeleton.joint_count());
  const Pose rest = rest_pose(skeleton);
  LocalToModelJob{&skeleton, &rest, Transform::Identity(), model}.run();
  for (Transform& t : model) t = t.inverse();
  return model;
}

}  // namespace marionette
