#pragma once
// The built-in character as a fitting target, synthetic landmarks of known poses seen by a camera, and the
// errors of a fit against those poses (MPJPE and PA-MPJPE over the 12 limb joints, in millimetres).
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "marionette/capture/landmark_fit.hpp"
#include "marionette/capture/pose_error.hpp"
#include "marionette/capture/synthetic_landmarks.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette::testing {

struct BuiltinTarget {
  Character character = builtin_character();
  HumanoidReference reference = find_humanoid_reference(character.skeleton, &character.clips.front(), std::nullopt);
  LandmarkFitRig rig =
      build_landmark_fit_rig(character.skeleton, character.layout(), reference.detection.map, reference.pose);
};

inline constexpr double kBuiltinUnitsPerMetre = 100.0;  // the built-in character is in centimetres

// A 640x480 camera `distance` rig units from `centre` at `yaw_degrees` around it (0: in front of the rig's
// reference facing), 0.3 leg lengths above it, looking at it.
inline SyntheticView orbit_view(const LandmarkFitRig& rig, const Eigen::Vector3d& centre, double yaw_degrees,
                                double distance) {
  const double yaw = yaw_degrees * std::numbers::pi / 180.0;
  const Eigen::Vector3d out = std::cos(yaw) * rig.body.col(2) + std::sin(yaw) * rig.body.col(0);
  SyntheticView view;
  view.camera = {640, 480, kDefaultVerticalFovDegrees};
  view.position = centre + distance * out + 0.3 * rig.leg_length * rig.body.col(1);
  view.target = centre;
  return view;
}

struct FitErrors {
  double mpjpe = 0.0, pa_mpjpe = 0.0, root = 0.0;  // mm: hip-centred, Procrustes-aligned, the hips' position
  int fitted = 0;
};

inline std::vector<Eigen::Vector3d> in_camera(const Transform& camera_from, std::vector<Eigen::Vector3d> points) {
  for (Eigen::Vector3d& p : points) p = camera_from * p;
  return points;
}

// The limb joints of each fitted frame against the truth, in the camera's frame. `fitted_rig`: the rig the fit
// was onto where it is not the truth's (the same joints, other lengths).
inline FitErrors fit_errors(const LandmarkFitRig& rig, std::span<const Pose> truth, const LandmarkFitResult& fit,
                            const SyntheticView& view, double units_per_metre,
                            const LandmarkFitRig* fitted_rig = nullptr) {
  const Transform camera = camera_from_model(rig, view);
  const Transform fit_camera = fit.model_from_camera.inverse();
  FitErrors e;
  const double to_mm = 1000.0 / units_per_metre;
  for (std::size_t f = 0; f < truth.size() && f < fit.poses.size(); ++f) {
    if (!fit.poses[f]) continue;
    std::vector<Eigen::Vector3d> got =
        in_camera(fit_camera, limb_joint_positions(fitted_rig != nullptr ? *fitted_rig : rig, *fit.poses[f]));
    std::vector<Eigen::Vector3d> want = in_camera(camera, limb_joint_positions(rig, truth[f]));
    // kLimbRoles: the upper legs are 6 and 7.
    const Eigen::Vector3d got_hips = (got[6] + got[7]) / 2.0, want_hips = (want[6] + want[7]) / 2.0;
    e.root += (got_hips - want_hips).norm();
    e.pa_mpjpe += procrustes_aligned_mpjpe(got, want);
    for (Eigen::Vector3d& p : got) p -= got_hips;
    for (Eigen::Vector3d& p : want) p -= want_hips;
    e.mpjpe += mean_per_joint_position_error(got, want);
    ++e.fitted;
  }
  if (e.fitted > 0) {
    e.mpjpe *= to_mm / e.fitted;
    e.pa_mpjpe *= to_mm / e.fitted;
    e.root *= to_mm / e.fitted;
  }
  return e;
}

// Synthetic landmarks of `truth` seen from `view`, fitted, and the errors.
inline FitErrors fit_synthetic(const LandmarkFitRig& rig, std::span<const Pose> truth, const SyntheticView& view,
                               const SyntheticNoise& noise, bool world, LandmarkFitOptions options,
                               LandmarkFitResult* kept = nullptr) {
  const LandmarkSequence landmarks = synthetic_landmarks(rig, truth, 30.0, view, noise, kBuiltinUnitsPerMetre, world);
  options.input = world ? LandmarkInput::Automatic : LandmarkInput::Image;
  LandmarkFitResult fit;
  LandmarkFitJob{&rig, &landmarks, options, &fit}.run();
  const FitErrors e = fit_errors(rig, truth, fit, view, kBuiltinUnitsPerMetre);
  if (kept != nullptr) *kept = std::move(fit);
  return e;
}

}  // namespace marionette::testing
