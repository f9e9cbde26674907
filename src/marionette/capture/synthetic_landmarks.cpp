#include "marionette/capture/synthetic_landmarks.hpp"

#include <random>

#include <Eigen/Geometry>

#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

using L = BodyLandmark;
constexpr std::size_t at(L landmark) { return static_cast<std::size_t>(landmark); }

struct Offset {
  L landmark;
  int joint;               // 0 head, 1 left foot, 2 right foot
  Eigen::Vector3d offset;  // leg lengths along left, up, forward
};

}  // namespace

Transform camera_from_model(const LandmarkFitRig& rig, const SyntheticView& view) {
  const Eigen::Vector3d up = rig.body.col(1);
  const Eigen::Vector3d z = (view.target - view.position).normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();  // image right, with image down = -up: x = y z
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d rotation;
  rotation.row(0) = x;
  rotation.row(1) = y;
  rotation.row(2) = z;
  Transform t = Transform::Identity();
  t.linear() = rotation;
  t.translation() = -rotation * view.position;
  return t;
}

LandmarkSequence synthetic_landmarks(const LandmarkFitRig& rig, std::span<const Pose> poses, double fps,
                                     const SyntheticView& view, const SyntheticNoise& noise, double rig_units_per_metre,
                                     bool world) {
  const Skeleton& s = *rig.skeleton;
  const Transform camera = camera_from_model(rig, view);
  std::mt19937 random(noise.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const auto draw = [&](double sigma) {
    return Eigen::Vector3d(sigma * gauss(random), sigma * gauss(random), sigma * gauss(random));
  };
  std::array<Eigen::Vector3d, kBodyLandmarkCount> world_offset{}, image_offset{};
  for (auto& o : world_offset) o = draw(noise.world_offset_metres);
  for (auto& o : image_offset) o = draw(noise.image_offset_pixels);
  const double leg = rig.leg_length;
  const std::array<Offset, 13> offsets = {{
      {L::left_ear, 0, {0.08, 0.10, 0.0}},
      {L::right_ear, 0, {-0.08, 0.10, 0.0}},
      {L::nose, 0, {0.0, 0.10, 0.12}},
      {L::left_eye, 0, {0.035, 0.13, 0.09}},
      {L::right_eye, 0, {-0.035, 0.13, 0.09}},
      {L::left_eye_inner, 0, {0.02, 0.13, 0.095}},
      {L::right_eye_inner, 0, {-0.02, 0.13, 0.095}},
      {L::left_eye_outer, 0, {0.05, 0.13, 0.08}},
      {L::right_eye_outer, 0, {-0.05, 0.13, 0.08}},
      {L::mouth_left, 0, {0.03, 0.05, 0.10}},
      {L::mouth_right, 0, {-0.03, 0.05, 0.10}},
      {L::left_heel, 1, {0.0, -0.06, -0.07}},
      {L::right_heel, 2, {0.0, -0.06, -0.07}},
  }};
  std::vector<Transform> model(static_cast<std::size_t>(s.joint_count())), reference(model.size());
  LocalToModelJob{&s, &rig.reference, Transform::Identity(), reference}.run();
  std::vector<Eigen::Vector3d> sites(s.end_sites().size());
  LandmarkSequence out;
  out.width = view.camera.width;
  out.height = view.camera.height;
  out.fps = fps;
  out.model = "synthetic";
  for (std::size_t f = 0; f < poses.size(); ++f) {
    LocalToModelJob{&s, &poses[f], Transform::Identity(), model}.run();
    end_site_positions(s, model, sites);
    std::array<Eigen::Vector3d, kBodyLandmarkCount> p{};
    const auto joint = [&](int j) { return model[static_cast<std::size_t>(j)].translation(); };
    for (int i = 0; i < kBodyLandmarkCount; ++i) {
      const int j = rig.landmark_joint[static_cast<std::size_t>(i)];
      p[static_cast<std::size_t>(i)] = j >= 0 ? Eigen::Vector3d(joint(j)) : Eigen::Vector3d::Zero();
    }
    for (int side = 0; side < 2; ++side)
      if (rig.toe_tip_sites[side] >= 0)
        p[at(side == 0 ? L::left_foot_index : L::right_foot_index)] =
            sites[static_cast<std::size_t>(rig.toe_tip_sites[side])];
    const std::array<int, 3> carriers = {rig.head, rig.feet[0], rig.feet[1]};
    for (const Offset& o : offsets) {
      const int j = carriers[static_cast<std::size_t>(o.joint)];
      const Eigen::Matrix3d turn =
          model[static_cast<std::size_t>(j)].linear() * reference[static_cast<std::size_t>(j)].linear().inverse();
      p[at(o.landmark)] = joint(j) + turn * (rig.body * (leg * o.offset));
    }
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d along = (joint(rig.hands[side]) - joint(rig.forearms[side])).normalized();
      for (L finger : side == 0 ? std::array{L::left_pinky, L::left_index, L::left_thumb}
                                : std::array{L::right_pinky, L::right_index, L::right_thumb})
        p[at(finger)] = joint(rig.hands[side]) + 0.1 * leg * along;
    }
    const Eigen::Vector3d hip_mid = (p[at(L::left_hip)] + p[at(L::right_hip)]) / 2.0;
    const Eigen::Vector3d hip_camera = camera * hip_mid;
    LandmarkFrame frame;
    frame.time = static_cast<double>(f) / fps;
    frame.score = 1.0f;
    if (world) frame.world.emplace();
    for (int i = 0; i < kBodyLandmarkCount; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Eigen::Vector3d c = camera * p[k];
      const Eigen::Vector2d pixel =
          view.camera.project(c) + (image_offset[k] + draw(noise.image_jitter_pixels)).head<2>();
      frame.image[k] = {static_cast<float>(pixel.x()), static_cast<float>(pixel.y()),
                        static_cast<float>((c.z() - hip_camera.z()) * view.camera.focal() / hip_camera.z()), 1.0f};
      if (world)
        (*frame.world)[k] = ((camera.linear() * (p[k] - hip_mid)) / rig_units_per_metre + world_offset[k] +
                             draw(noise.world_jitter_metres))
                                .cast<float>();
    }
    out.frames.emplace_back(std::move(frame));
  }
  return out;
}

}  // namespace marionette
