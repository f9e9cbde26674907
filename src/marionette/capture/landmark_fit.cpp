#include "marionette/capture/landmark_fit.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "marionette/ik/ik_solve_job.hpp"
#include "marionette/ik/two_bone_ik.hpp"
#include "marionette/retarget/retarget_clip.hpp"
#include "marionette/skeleton/local_to_model.hpp"

namespace marionette {
namespace {

using L = BodyLandmark;
constexpr std::size_t at(L landmark) { return static_cast<std::size_t>(landmark); }

// Columns left, up, forward from a left-pointing and an up-pointing vector (up made perpendicular to left).
Eigen::Matrix3d body_frame(const Eigen::Vector3d& left, const Eigen::Vector3d& up) {
  Eigen::Matrix3d frame;
  frame.col(0) = left.normalized();
  frame.col(1) = (up - frame.col(0).dot(up) * frame.col(0)).normalized();
  frame.col(2) = frame.col(0).cross(frame.col(1));
  return frame;
}

bool finite(const Eigen::Matrix3d& m) { return m.allFinite(); }

// v's direction, or `fallback` where v has none.
Eigen::Vector3d direction(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  const double n = v.norm();
  return n > 1e-9 && std::isfinite(n) ? Eigen::Vector3d(v / n) : fallback;
}

// The previous frame's rotations as a prior (each joint's turn from them, squared), added to an optional learned
// prior: -log p = prior_weight P(pose, latent) + w/2 sum_j |log(R_j R_prev,j^-1)|^2. The gradient of the second
// term over the left perturbation exp([w_j]) R_j is exactly the rotation vector log(R_j R_prev,j^-1); its
// Gauss-Newton Hessian is w I.
class SmoothedPrior final : public IkPosePrior {
 public:
  SmoothedPrior(const IkPosePrior* prior, double prior_weight, const Pose* previous, double weight)
      : prior_(prior), prior_weight_(prior_weight), previous_(previous), weight_(weight) {}

  bool covers(int joint) const override {
    return (previous_ != nullptr && weight_ > 0.0) || (prior_ != nullptr && prior_->covers(joint));
  }
  int latent_dimensions() const override { return prior_ != nullptr ? prior_->latent_dimensions() : 0; }
  void start_latent(const Pose& pose, Eigen::VectorXd& latent) const override {
    if (prior_ != nullptr)
      prior_->start_latent(pose, latent);
    else
      latent.resize(0);
  }
  double evaluate(const Pose& pose, const Eigen::VectorXd& latent, Eigen::VectorXd* gradient,
                  Eigen::MatrixXd* hessian) const override {
    const Eigen::Index size = 3 * static_cast<Eigen::Index>(pose.joint_count()) + 3 + latent_dimensions();
    double value = 0.0;
    if (prior_ != nullptr) {
      value = prior_weight_ * prior_->evaluate(pose, latent, gradient, hessian);
      if (gradient != nullptr) *gradient *= prior_weight_;
      if (hessian != nullptr) *hessian *= prior_weight_;
    } else {
      if (gradient != nullptr) gradient->setZero(size);
      if (hessian != nullptr) hessian->setZero(size, size);
    }
    if (previous_ == nullptr || weight_ == 0.0) return value;
    for (int j = 0; j < pose.joint_count(); ++j) {
      Eigen::Quaterniond q =
          pose.rotations[static_cast<std::size_t>(j)] * previous_->rotations[static_cast<std::size_t>(j)].conjugate();
      if (q.w() < 0.0) q.coeffs() = -q.coeffs();
      const Eigen::AngleAxisd turn(q.normalized());
      const Eigen::Vector3d phi = turn.angle() * turn.axis();
      value += 0.5 * weight_ * phi.squaredNorm();
      if (gradient != nullptr) gradient->segment<3>(3 * j) += weight_ * phi;
      if (hessian != nullptr) hessian->block<3, 3>(3 * j, 3 * j).diagonal().array() += weight_;
    }
    return value;
  }

 private:
  const IkPosePrior* prior_;
  double prior_weight_;
  const Pose* previous_;
  double weight_;
};

int require(const HumanoidMap& map, HumanoidRole role, std::vector<std::string>& missing) {
  const int j = map.joint(role);
  if (j < 0) missing.emplace_back(humanoid_role_name(role));
  return j;
}

void model_transforms(const Skeleton& s, const Pose& pose, std::vector<Transform>& model) {
  model.resize(static_cast<std::size_t>(s.joint_count()));
  LocalToModelJob{&s, &pose, Transform::Identity(), model}.run();
}

struct Ray {
  int joint = -1;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double weight = 1.0;
};

// The camera-space translation t that best projects points + t onto their pixels: the projection equations
// multiplied out, f (x + t_x) - u (z + t_z) = 0 and the same in y (u, v from the principal point), so that it is
// linear least squares (the image error weighted by depth, which is about the same for every joint of a body).
// With `depth`, t_z is fixed so that the points' mean depth is `depth`, and only t_x and t_y are fitted.
// Empty where there are fewer than 2 points or the fit puts them behind the camera.
std::optional<Eigen::Vector3d> fit_translation(const PinholeCamera& camera, std::span<const Eigen::Vector3d> points,
                                               std::span<const Eigen::Vector2d> pixels, std::span<const double> weights,
                                               std::optional<double> depth = std::nullopt) {
  const double f = camera.focal(), cx = camera.width / 2.0, cy = camera.height / 2.0;
  if (points.size() < 2) return std::nullopt;
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  double mean_z = 0.0;
  for (const Eigen::Vector3d& p : points) mean_z += p.z() / static_cast<double>(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& w = points[i];
    const double u = pixels[i].x() - cx, v = pixels[i].y() - cy;
    const Eigen::Vector3d a(f, 0.0, -u), b(0.0, f, -v);
    normal += weights[i] * (a * a.transpose() + b * b.transpose());
    rhs += weights[i] * (a * (u * w.z() - f * w.x()) + b * (v * w.z() - f * w.y()));
  }
  if (depth) {  // t_z known: move its column to the right-hand side
    const double tz = *depth - mean_z;
    normal(2, 2) = 1.0;
    rhs.head<2>() -= normal.block<2, 1>(0, 2) * tz;
    normal.block<2, 1>(0, 2).setZero();
    normal.block<1, 2>(2, 0).setZero();
    rhs(2) = tz;
  }
  const Eigen::Vector3d t = normal.ldlt().solve(rhs);
  for (const Eigen::Vector3d& p : points)
    if (!(p.z() + t.z() > 0.0)) return std::nullopt;
  if (!t.allFinite()) return std::nullopt;
  return t;
}

// Everything one run needs between frames.
class Fitter {
 public:
  Fitter(const LandmarkFitRig& rig, const LandmarkFitOptions& options, const PinholeCamera& camera)
      : rig_(rig), options_(options), camera_(camera), workspace_(std::make_unique<IkWorkspace>()) {
    model_from_camera_ = rig.body * Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  }

  // The fit's frame: model = model_from_camera_ camera + offset_, the offset set at the first frame fitted so
  // that the hips are as high over the origin as the rig's in its reference (a prior scores the hips' height:
  // with the camera at the origin they would be far off it).
  Transform model_from_camera() const {
    Transform t = Transform::Identity();
    t.linear() = model_from_camera_;
    t.translation() = offset_.value_or(Eigen::Vector3d::Zero());
    return t;
  }
  Eigen::Vector3d to_model(const Eigen::Vector3d& camera_point) {
    const Eigen::Vector3d up = rig_.body.col(1);
    const Eigen::Vector3d p = model_from_camera_ * camera_point;
    if (!offset_) offset_ = (up.dot(rig_.reference_positions[static_cast<std::size_t>(rig_.hips)]) - up.dot(p)) * up;
    return p + *offset_;
  }
  Eigen::Vector3d to_camera(const Eigen::Vector3d& model_point) const {
    return model_from_camera_.transpose() * (model_point - offset_.value_or(Eigen::Vector3d::Zero()));
  }

  // Model-space landmarks (camera at the origin) from world landmarks in metres and the camera translation.
  void world_landmarks(const LandmarkFrame& frame, double metres_to_rig, Eigen::Vector3d& translation) {
    points_.clear();
    pixels_.clear();
    weights_.clear();
    for (int i = 0; i < kBodyLandmarkCount; ++i) {
      const ImageLandmark& image = frame.image[static_cast<std::size_t>(i)];
      if (!(image.visibility >= options_.min_visibility)) continue;
      points_.push_back((*frame.world)[static_cast<std::size_t>(i)].cast<double>());
      pixels_.emplace_back(image.x, image.y);
      weights_.push_back(image.visibility);
    }
    const std::optional<Eigen::Vector3d> fitted = fit_translation(camera_, points_, pixels_, weights_);
    if (fitted) translation = *fitted;
    to_model(metres_to_rig * translation);  // the hips' centre sets the offset at the first frame
    for (int i = 0; i < kBodyLandmarkCount; ++i) {
      const ImageLandmark& image = frame.image[static_cast<std::size_t>(i)];
      Eigen::Vector3d p = (*frame.world)[static_cast<std::size_t>(i)].cast<double>() + translation;
      // A seen joint part of the way onto its pixel's ray, at the depth the world landmark gives (see
      // image_weight).
      if (fitted && rig_.landmark_joint[static_cast<std::size_t>(i)] >= 0 && p.z() > 0.0 &&
          image.visibility >= options_.min_visibility) {
        const Eigen::Vector3d ray = camera_.ray(image.x, image.y);
        p += options_.image_weight * (ray * (p.z() / ray.z()) - p);
      }
      landmarks_[static_cast<std::size_t>(i)] = to_model(metres_to_rig * p);
    }
  }

  // The targets with the rig's bone lengths from landmarks_ (see the header).
  void world_targets(const LandmarkFrame& frame) {
    effectors_.clear();
    const auto& p = landmarks_;
    const auto& ref = rig_.reference_positions;
    const auto r = [&](int joint) { return ref[static_cast<std::size_t>(joint)]; };
    const auto visible = [&](L l) { return frame.image[at(l)].visibility >= options_.min_visibility; };
    const auto add = [&](int joint, const Eigen::Vector3d& target, double weight) {
      if (joint >= 0 && target.allFinite()) effectors_.push_back({joint, target, weight});
    };
    const Eigen::Vector3d hip_mid = (p[at(L::left_hip)] + p[at(L::right_hip)]) / 2.0;
    const Eigen::Vector3d shoulder_mid = (p[at(L::left_shoulder)] + p[at(L::right_shoulder)]) / 2.0;
    const Eigen::Vector3d ref_hip_mid = (r(rig_.upper_legs[0]) + r(rig_.upper_legs[1])) / 2.0;
    const Eigen::Vector3d ref_shoulder_mid = (r(rig_.upper_arms[0]) + r(rig_.upper_arms[1])) / 2.0;
    const Eigen::Matrix3d pelvis = body_frame(p[at(L::left_hip)] - p[at(L::right_hip)], shoulder_mid - hip_mid);
    if (!finite(pelvis)) return;
    pelvis_turn_ = pelvis * rig_.body.transpose();
    hips_target_ = hip_mid + pelvis_turn_ * (r(rig_.hips) - ref_hip_mid);
    add(rig_.hips, hips_target_, 1.0);
    auto& upper_legs = roots_[1];
    auto& upper_arms = roots_[0];
    pelvis_ = pelvis;
    for (int side = 0; side < 2; ++side) {
      upper_legs[side] = hip_mid + pelvis_turn_ * (r(rig_.upper_legs[side]) - ref_hip_mid);
      add(rig_.upper_legs[side], upper_legs[side], 1.0);
    }
    const Eigen::Vector3d ref_up = rig_.body.col(1);
    const Eigen::Vector3d chest_base =
        hip_mid + (ref_shoulder_mid - ref_hip_mid).norm() * direction(shoulder_mid - hip_mid, pelvis.col(1));
    const Eigen::Matrix3d shoulders =
        body_frame(p[at(L::left_shoulder)] - p[at(L::right_shoulder)], shoulder_mid - hip_mid);
    if (!finite(shoulders)) return;
    const Eigen::Matrix3d chest_turn = shoulders * rig_.chest_frame.transpose();
    shoulders_ = shoulders;
    add(rig_.chest, chest_base + chest_turn * (r(rig_.chest) - ref_shoulder_mid), 1.0);
    for (int side = 0; side < 2; ++side) {
      upper_arms[side] = chest_base + chest_turn * (r(rig_.upper_arms[side]) - ref_shoulder_mid);
      add(rig_.upper_arms[side], upper_arms[side], 1.0);
    }
    const Eigen::Vector3d ears = (p[at(L::left_ear)] + p[at(L::right_ear)]) / 2.0;
    if (visible(L::left_ear) || visible(L::right_ear) || visible(L::nose))
      add(rig_.head, chest_base + (r(rig_.head) - ref_shoulder_mid).norm() * direction(ears - shoulder_mid, ref_up),
          0.5);
    // Out along each limb: the landmark bone's direction, the rig's length. A joint the image does not show
    // still gets its target: the world landmarks are the model's estimate of the whole body, and without a
    // target a hidden hand or foot would stay where the last frame that showed it left it.
    // limb_directions_ (set_limb_choice), where set, in place of the landmarks' directions.
    const auto limb = [&](int from_joint, int to_joint, const Eigen::Vector3d& from, L a, L b, int index, int segment) {
      const Eigen::Vector3d fallback = direction(r(to_joint) - r(from_joint), -ref_up);
      const Eigen::Vector3d seen =
          limb_directions_ ? (*limb_directions_)[static_cast<std::size_t>(index)][static_cast<std::size_t>(segment)]
                           : Eigen::Vector3d(p[at(b)] - p[at(a)]);
      const Eigen::Vector3d to = from + (r(to_joint) - r(from_joint)).norm() * direction(seen, fallback);
      add(to_joint, to, 1.0);
      return to;
    };
    constexpr std::array<std::array<L, 4>, 2> arms = {
        {{L::left_shoulder, L::left_elbow, L::left_wrist, L::left_hip},
         {L::right_shoulder, L::right_elbow, L::right_wrist, L::right_hip}}};
    constexpr std::array<std::array<L, 4>, 2> legs = {
        {{L::left_hip, L::left_knee, L::left_ankle, L::left_foot_index},
         {L::right_hip, L::right_knee, L::right_ankle, L::right_foot_index}}};
    for (int side = 0; side < 2; ++side) {
      const auto& arm = arms[static_cast<std::size_t>(side)];
      const Eigen::Vector3d elbow =
          limb(rig_.upper_arms[side], rig_.forearms[side], upper_arms[side], arm[0], arm[1], side, 0);
      limb(rig_.forearms[side], rig_.hands[side], elbow, arm[1], arm[2], side, 1);
      const auto& leg = legs[static_cast<std::size_t>(side)];
      const Eigen::Vector3d knee =
          limb(rig_.upper_legs[side], rig_.lower_legs[side], upper_legs[side], leg[0], leg[1], 2 + side, 0);
      const Eigen::Vector3d ankle = limb(rig_.lower_legs[side], rig_.feet[side], knee, leg[1], leg[2], 2 + side, 1);
      const int toes = rig_.toes[side];
      if (toes >= 0 && visible(leg[3])) {
        // foot_index is the toe tip: the rig's ankle-to-tip turns onto the landmarks' and carries the toes joint.
        const Eigen::Vector3d tip = rig_.toe_tips[side] - r(rig_.feet[side]);
        const Eigen::Vector3d seen = p[at(leg[3])] - p[at(leg[2])];
        if (tip.norm() > 1e-9 && seen.norm() > 1e-9)
          add(toes, ankle + Eigen::Quaterniond::FromTwoVectors(tip, seen) * (r(toes) - r(rig_.feet[side])), 0.5);
      }
    }
  }

  // The limbs of the last world_targets as limb_depth reads them (camera space): the roots placed with the
  // torso, the rays of the root's, middle and end joints' pixels, the world landmarks, the rig's lengths.
  LimbDepthFrame limb_views(const LandmarkFrame& frame) const {
    constexpr std::array<std::array<L, 3>, kDepthLimbCount> limbs = {
        {{L::left_shoulder, L::left_elbow, L::left_wrist},
         {L::right_shoulder, L::right_elbow, L::right_wrist},
         {L::left_hip, L::left_knee, L::left_ankle},
         {L::right_hip, L::right_knee, L::right_ankle}}};
    const Eigen::Matrix3d camera_from_model = model_from_camera_.transpose();
    LimbDepthFrame out;
    out.time = frame.time;
    for (std::size_t l = 0; l < limbs.size(); ++l) {
      const bool leg = l >= 2;
      const std::size_t side = l % 2;
      const std::array<int, 3> joints = leg ? std::array{rig_.upper_legs[side], rig_.lower_legs[side], rig_.feet[side]}
                                            : std::array{rig_.upper_arms[side], rig_.forearms[side], rig_.hands[side]};
      LimbView& v = out.limbs[l];
      v.leg = leg;
      v.root = to_camera(roots_[leg ? 1 : 0][side]);
      v.torso = camera_from_model * (leg ? pelvis_ : shoulders_);
      for (std::size_t j = 0; j < 3; ++j) {
        const ImageLandmark& image = frame.image[at(limbs[l][j])];
        v.rays[j] = camera_.ray(image.x, image.y);
        v.estimate[j] = to_camera(landmarks_[at(limbs[l][j])]);
      }
      for (std::size_t j = 0; j < 2; ++j) {
        v.lengths[j] = (rig_.reference_positions[static_cast<std::size_t>(joints[j + 1])] -
                        rig_.reference_positions[static_cast<std::size_t>(joints[j])])
                           .norm();
      }
    }
    return out;
  }

  // world_targets' limb directions until the next call: each segment the world landmarks' (as limb_views saw
  // them) with its depth's sign where `choice` gives one; none: the landmarks' own.
  void set_limb_choice(const LimbDepthFrame* views, const std::optional<LimbDepthChoice>& choice) {
    limb_directions_.reset();
    if (views == nullptr || !choice) return;
    auto& d = limb_directions_.emplace();
    for (std::size_t l = 0; l < kDepthLimbCount; ++l)
      for (std::size_t j = 0; j < 2; ++j) {
        const std::array<Eigen::Vector3d, 3>& e = views->limbs[l].estimate;
        Eigen::Vector3d segment = e[j + 1] - e[j];
        const int sign = choice->signs[l][j];
        if (sign * segment.z() < 0.0) segment.z() = -segment.z();
        d[l][j] = model_from_camera_ * segment;
      }
  }

  // The reference pose with its hips turned by `turn` (model space) and moved so that `joint` is at `position`.
  void place_reference(const Eigen::Matrix3d& turn, int joint, const Eigen::Vector3d& position, Pose& pose) {
    pose = rig_.reference;
    const Skeleton& s = *rig_.skeleton;
    model_transforms(s, pose, model_);
    const int parent = s.joint(rig_.hips).parent;
    const Eigen::Quaterniond world(turn * model_[static_cast<std::size_t>(rig_.hips)].linear());
    const Eigen::Quaterniond parent_world = parent >= 0
                                                ? Eigen::Quaterniond(model_[static_cast<std::size_t>(parent)].linear())
                                                : Eigen::Quaterniond::Identity();
    pose.rotations[static_cast<std::size_t>(rig_.hips)] = (parent_world.conjugate() * world).normalized();
    model_transforms(s, pose, model_);
    const Eigen::Vector3d move = position - model_[static_cast<std::size_t>(joint)].translation();
    for (int root : s.roots()) pose.translations[static_cast<std::size_t>(root)] += move;
  }

  // `joint` turned by `turn` in model space.
  void turn_joint(Pose& pose, int joint, const Eigen::Quaterniond& turn) {
    const Skeleton& s = *rig_.skeleton;
    model_transforms(s, pose, model_);
    const int parent = s.joint(joint).parent;
    const Eigen::Quaterniond parent_world = parent >= 0
                                                ? Eigen::Quaterniond(model_[static_cast<std::size_t>(parent)].linear())
                                                : Eigen::Quaterniond::Identity();
    const Eigen::Quaterniond world = turn * Eigen::Quaterniond(model_[static_cast<std::size_t>(joint)].linear());
    pose.rotations[static_cast<std::size_t>(joint)] = (parent_world.conjugate() * world).normalized();
  }

  // The 2D fit's first pose: arms hanging down, elbows and knees a little bent the way bodies bend. From a
  // T-pose with straight limbs the fit would swing the arms through the depth it cannot see, and a straight
  // knee or elbow has no side to bend to: either is as near.
  void natural_start(Pose& pose) {
    const Eigen::Vector3d up = rig_.body.col(1);
    model_transforms(*rig_.skeleton, pose, model_);
    const auto position = [&](int joint) { return model_[static_cast<std::size_t>(joint)].translation(); };
    // The turned body's left: its knees and elbows bend about it.
    const Eigen::Vector3d left = (position(rig_.upper_legs[0]) - position(rig_.upper_legs[1])).normalized();
    const auto bend = [&](double degrees) {
      return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * std::numbers::pi / 180.0, -left));
    };
    for (int side = 0; side < 2; ++side) {
      model_transforms(*rig_.skeleton, pose, model_);
      const int arm = rig_.upper_arms[side];
      turn_joint(pose, arm, Eigen::Quaterniond::FromTwoVectors(position(rig_.hands[side]) - position(arm), -up));
      turn_joint(pose, rig_.forearms[side], bend(20.0));     // the hand forward
      turn_joint(pose, rig_.upper_legs[side], bend(10.0));   // the knee forward
      turn_joint(pose, rig_.lower_legs[side], bend(-20.0));  // the ankle back under it
    }
  }

  void world_start(Pose& pose) { place_reference(pelvis_turn_, rig_.hips, hips_target_, pose); }

  // Rays of the visible landmarks that give joints, and the ears' for the head.
  void image_rays(const LandmarkFrame& frame) {
    rays_.clear();
    for (int i = 0; i < kBodyLandmarkCount; ++i) {
      const int joint = rig_.landmark_joint[static_cast<std::size_t>(i)];
      const ImageLandmark& l = frame.image[static_cast<std::size_t>(i)];
      if (joint < 0 || !(l.visibility >= options_.min_visibility)) continue;
      rays_.push_back({joint, {l.x, l.y}, joint == rig_.toes[0] || joint == rig_.toes[1] ? 0.5 : 1.0});
    }
    const ImageLandmark& left = frame.image[at(L::left_ear)];
    const ImageLandmark& right = frame.image[at(L::right_ear)];
    const bool l = left.visibility >= options_.min_visibility, r = right.visibility >= options_.min_visibility;
    if (l || r) {
      const double x = l && r ? (left.x + right.x) / 2.0 : (l ? left.x : right.x);
      const double y = l && r ? (left.y + right.y) / 2.0 : (l ? left.y : right.y);
      rays_.push_back({rig_.head, {x, y}, 0.5});
    }
  }
  std::size_t ray_count() const { return rays_.size(); }
  // Where the 2D fit holds the body's mean depth (camera z, rig units); none: free.
  void hold_depth(std::optional<double> depth) { depth_ = depth; }

  // How far from the camera a body of the rig's size is that looks this size in the image: the largest ratio
  // of the torso's and each leg's length in pixels to the rig's (foreshortening only shortens them).
  double image_depth(const LandmarkFrame& frame) const {
    const auto& im = frame.image;
    const auto seen = [&](L l) { return im[at(l)].visibility >= options_.min_visibility; };
    const auto pixel = [&](L l) { return Eigen::Vector2d(im[at(l)].x, im[at(l)].y); };
    const auto& ref = rig_.reference_positions;
    const auto r = [&](int joint) { return ref[static_cast<std::size_t>(joint)]; };
    double pixels_per_unit = 0.0;  // the largest: foreshortening only shortens
    const auto measure = [&](double pixels, double length) {
      if (length > 0.0) pixels_per_unit = std::max(pixels_per_unit, pixels / length);
    };
    if (seen(L::left_shoulder) && seen(L::right_shoulder) && seen(L::left_hip) && seen(L::right_hip))
      measure(
          ((pixel(L::left_shoulder) + pixel(L::right_shoulder)) - (pixel(L::left_hip) + pixel(L::right_hip))).norm() /
              2.0,
          ((r(rig_.upper_arms[0]) + r(rig_.upper_arms[1])) - (r(rig_.upper_legs[0]) + r(rig_.upper_legs[1]))).norm() /
              2.0);
    constexpr std::array<std::array<L, 3>, 2> legs = {
        {{L::left_hip, L::left_knee, L::left_ankle}, {L::right_hip, L::right_knee, L::right_ankle}}};
    for (int side = 0; side < 2; ++side) {
      const auto& leg = legs[static_cast<std::size_t>(side)];
      if (seen(leg[0]) && seen(leg[1]) && seen(leg[2]))
        measure((pixel(leg[1]) - pixel(leg[0])).norm() + (pixel(leg[2]) - pixel(leg[1])).norm(),
                (r(rig_.lower_legs[side]) - r(rig_.upper_legs[side])).norm() +
                    (r(rig_.feet[side]) - r(rig_.lower_legs[side])).norm());
    }
    // Nothing measurable: a person a third of the image high.
    if (pixels_per_unit <= 0.0) pixels_per_unit = camera_.height / (3.0 * rig_.leg_length);
    return camera_.focal() / pixels_per_unit;
  }

  // The first pose of a run from image landmarks: the reference facing the camera (or away from it where the
  // person's left is on the image's left), at image_depth.
  void image_start(const LandmarkFrame& frame, Pose& pose) {
    const auto& im = frame.image;
    const auto seen = [&](L l) { return im[at(l)].visibility >= options_.min_visibility; };
    const auto pixel = [&](L l) { return Eigen::Vector2d(im[at(l)].x, im[at(l)].y); };
    const double depth = image_depth(frame);
    Eigen::Vector2d centre(camera_.width / 2.0, camera_.height / 2.0);
    double count = 0.0;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (L l : {L::left_hip, L::right_hip, L::left_shoulder, L::right_shoulder})
      if (seen(l)) {
        sum += pixel(l);
        count += 1.0;
      }
    if (count > 0.0) centre = sum / count;
    const Eigen::Vector3d ray = camera_.ray(centre.x(), centre.y());
    const Eigen::Vector3d body_centre = to_model(ray * (depth / ray.z()));
    // The heading: left on the image's right faces the camera (the rig's forward), on its left away; how wide
    // the shoulders and hips look against the rig's at that depth gives the turn's cosine, and which way the
    // toes (or the nose) point from the ankles (the ears) in the image its side.
    const auto& ref = rig_.reference_positions;
    const auto r = [&](int joint) { return ref[static_cast<std::size_t>(joint)]; };
    double facing = 0.0, width = 0.0;
    for (auto [left, right, a, b] :
         {std::tuple{L::left_shoulder, L::right_shoulder, rig_.upper_arms[0], rig_.upper_arms[1]},
          std::tuple{L::left_hip, L::right_hip, rig_.upper_legs[0], rig_.upper_legs[1]}})
      if (seen(left) && seen(right)) {
        facing += im[at(left)].x - im[at(right)].x;
        width = std::max(width, std::abs(im[at(left)].x - im[at(right)].x) * depth /
                                    (camera_.focal() * std::max((r(a) - r(b)).norm(), 1e-9)));
      }
    double side = 0.0;
    for (auto [from, to] :
         {std::pair{L::left_ankle, L::left_foot_index}, std::pair{L::right_ankle, L::right_foot_index},
          std::pair{L::left_ear, L::nose}, std::pair{L::right_ear, L::nose}})
      if (seen(from) && seen(to)) side += im[at(to)].x - im[at(from)].x;
    const double across = std::acos(std::clamp(width, 0.0, 1.0));
    const double heading = (side < 0.0 ? -1.0 : 1.0) * (facing < 0.0 ? std::numbers::pi - across : across);
    place_reference(Eigen::AngleAxisd(heading, rig_.body.col(1)).toRotationMatrix(), rig_.hips, Eigen::Vector3d::Zero(),
                    pose);
    natural_start(pose);
    model_transforms(*rig_.skeleton, pose, model_);
    const Eigen::Vector3d middle = (model_[static_cast<std::size_t>(rig_.upper_legs[0])].translation() +
                                    model_[static_cast<std::size_t>(rig_.upper_legs[1])].translation() +
                                    model_[static_cast<std::size_t>(rig_.upper_arms[0])].translation() +
                                    model_[static_cast<std::size_t>(rig_.upper_arms[1])].translation()) /
                                   4.0;
    for (int root : rig_.skeleton->roots()) pose.translations[static_cast<std::size_t>(root)] += body_centre - middle;
  }

  // One round of the 2D fit: the body moved to project best onto the landmarks, then each joint's target the
  // point of its ray at the joint's depth (the nearest point of the ray would pull every joint a little towards
  // the camera, and the body drifts there round after round), IK.
  double image_round(Pose& pose, const Pose* previous, int prior_iterations, int ik_iterations) {
    const Skeleton& s = *rig_.skeleton;
    model_transforms(s, pose, model_);
    points_.clear();
    pixels_.clear();
    weights_.clear();
    for (const Ray& ray : rays_) {
      points_.push_back(to_camera(model_[static_cast<std::size_t>(ray.joint)].translation()));
      pixels_.push_back(ray.pixel);
      weights_.push_back(ray.weight);
    }
    const std::optional<Eigen::Vector3d> move = fit_translation(camera_, points_, pixels_, weights_, depth_);
    if (!move) return -1.0;
    for (int root : s.roots()) pose.translations[static_cast<std::size_t>(root)] += model_from_camera_ * *move;
    effectors_.clear();
    for (std::size_t i = 0; i < rays_.size(); ++i) {
      const Eigen::Vector3d p = points_[i] + *move;
      const Eigen::Vector3d ray = camera_.ray(rays_[i].pixel.x(), rays_[i].pixel.y());
      effectors_.push_back({rays_[i].joint, to_model(ray * (p.z() / ray.z())), rays_[i].weight});
    }
    solve(pose, previous, prior_iterations, ik_iterations);
    return ray_residual(pose);
  }

  // The joints' mean distance from their rays.
  double ray_residual(const Pose& pose) {
    model_transforms(*rig_.skeleton, pose, model_);
    double sum = 0.0;
    for (const Ray& ray : rays_) {
      const Eigen::Vector3d p = to_camera(model_[static_cast<std::size_t>(ray.joint)].translation());
      const Eigen::Vector3d r = camera_.ray(ray.pixel.x(), ray.pixel.y());
      sum += (p - p.dot(r) * r).norm();
    }
    return rays_.empty() ? 0.0 : sum / static_cast<double>(rays_.size());
  }

  // IK from `pose` (in place) to effectors_, smoothed towards `previous` where given.
  double solve(Pose& pose, const Pose* previous, int prior_iterations, int ik_iterations) {
    const double smooth =
        options_.smoothness_radians > 0.0 ? 2.0 / (options_.smoothness_radians * options_.smoothness_radians) : 0.0;
    const SmoothedPrior prior(options_.prior, options_.prior_weight, previous, smooth);
    const bool with_prior = options_.prior != nullptr || (previous != nullptr && smooth > 0.0);
    IkSolveJob job;
    job.skeleton = rig_.skeleton;
    job.layout = rig_.layout;
    start_ = pose;
    job.start = &start_;
    job.effectors = effectors_;
    job.limits = options_.limits;
    job.options.solve_root_translation = true;
    job.options.max_iterations = ik_iterations;
    job.options.prior_iterations = prior_iterations;
    job.options.tolerance = options_.tolerance * rig_.leg_length;
    job.prior = with_prior ? &prior : nullptr;
    job.workspace = workspace_.get();
    job.output = &pose;
    const IkResult result = job.run();
    double sum = 0.0;
    for (std::size_t e = 0; e < effectors_.size() && e < result.residuals.size(); ++e) sum += result.residuals[e];
    return effectors_.empty() ? 0.0 : sum / static_cast<double>(effectors_.size());
  }

  std::size_t effector_count() const { return effectors_.size(); }

  double reprojection_error(const LandmarkFrame& frame, const Pose& pose) {
    model_transforms(*rig_.skeleton, pose, model_);
    double sum = 0.0;
    int count = 0;
    for (int i = 0; i < kBodyLandmarkCount; ++i) {
      const int joint = rig_.landmark_joint[static_cast<std::size_t>(i)];
      const ImageLandmark& l = frame.image[static_cast<std::size_t>(i)];
      if (joint < 0 || !(l.visibility >= options_.min_visibility)) continue;
      const Eigen::Vector3d camera_point = to_camera(model_[static_cast<std::size_t>(joint)].translation());
      sum += (camera_.project(camera_point) - Eigen::Vector2d(l.x, l.y)).norm();
      ++count;
    }
    return count > 0 ? sum / count : 0.0;
  }

 private:
  const LandmarkFitRig& rig_;
  const LandmarkFitOptions& options_;
  PinholeCamera camera_;
  Eigen::Matrix3d model_from_camera_;
  std::optional<Eigen::Vector3d> offset_;
  std::array<Eigen::Vector3d, kBodyLandmarkCount> landmarks_{};
  std::vector<IkEffector> effectors_;
  std::vector<Ray> rays_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<Eigen::Vector2d> pixels_;
  std::vector<double> weights_;
  std::optional<double> depth_;
  std::vector<Transform> model_;
  Eigen::Matrix3d pelvis_turn_ = Eigen::Matrix3d::Identity();
  // world_targets' torso (model space): the shoulders' and hips' joints (arms, legs; left, right) and frames.
  std::array<std::array<Eigen::Vector3d, 2>, 2> roots_{};
  Eigen::Matrix3d pelvis_ = Eigen::Matrix3d::Identity(), shoulders_ = Eigen::Matrix3d::Identity();
  std::optional<std::array<std::array<Eigen::Vector3d, 2>, kDepthLimbCount>> limb_directions_;
  Eigen::Vector3d hips_target_ = Eigen::Vector3d::Zero();
  Pose start_;
  std::unique_ptr<IkWorkspace> workspace_;
};

// The person's leg length in metres: the median over frames of both legs' hip-knee-ankle lengths.
double person_leg_length(const LandmarkSequence& sequence) {
  std::vector<double> lengths;
  for (const auto& frame : sequence.frames) {
    if (!frame || !frame->world) continue;
    const auto& w = *frame->world;
    const auto d = [&](L a, L b) { return static_cast<double>((w[at(a)] - w[at(b)]).norm()); };
    lengths.push_back((d(L::left_hip, L::left_knee) + d(L::left_knee, L::left_ankle) + d(L::right_hip, L::right_knee) +
                       d(L::right_knee, L::right_ankle)) /
                      2.0);
  }
  if (lengths.empty()) return 0.0;
  const auto middle = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
  std::nth_element(lengths.begin(), middle, lengths.end());
  return *middle;
}

}  // namespace

double PinholeCamera::focal() const {
  return height / (2.0 * std::tan(vertical_fov_degrees * std::numbers::pi / 360.0));
}

Eigen::Vector2d PinholeCamera::project(const Eigen::Vector3d& p) const {
  const double f = focal();
  return {f * p.x() / p.z() + width / 2.0, f * p.y() / p.z() + height / 2.0};
}

Eigen::Vector3d PinholeCamera::ray(double x, double y) const {
  return Eigen::Vector3d(x - width / 2.0, y - height / 2.0, focal()).normalized();
}

LandmarkFitRig build_landmark_fit_rig(const Skeleton& skeleton, const ChannelLayout* layout, const HumanoidMap& map,
                                      const Pose& reference) {
  if (const std::string problem = validate_humanoid_map(skeleton, map); !problem.empty())
    throw std::invalid_argument(problem);
  if (reference.joint_count() != skeleton.joint_count())
    throw std::invalid_argument("landmark fitting: the reference pose does not fit the skeleton");
  LandmarkFitRig rig;
  rig.skeleton = &skeleton;
  rig.layout = layout;
  rig.map = map;
  rig.reference = reference;
  std::vector<std::string> missing;
  rig.hips = require(map, HumanoidRole::Hips, missing);
  rig.chest = require(map, HumanoidRole::Spine, missing);
  rig.head = require(map, HumanoidRole::Head, missing);
  for (int side = 0; side < 2; ++side) {
    const auto role = [&](HumanoidRole left) { return sided(left, static_cast<BodySide>(side)); };
    rig.upper_arms[side] = require(map, role(HumanoidRole::LeftUpperArm), missing);
    rig.forearms[side] = require(map, role(HumanoidRole::LeftForearm), missing);
    rig.hands[side] = require(map, role(HumanoidRole::LeftHand), missing);
    rig.upper_legs[side] = require(map, role(HumanoidRole::LeftUpperLeg), missing);
    rig.lower_legs[side] = require(map, role(HumanoidRole::LeftLowerLeg), missing);
    rig.feet[side] = require(map, role(HumanoidRole::LeftFoot), missing);
    rig.toes[side] = map.joint(role(HumanoidRole::LeftToes));
  }
  if (!missing.empty()) {
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw std::invalid_argument("landmark fitting: expected a humanoid map with arms and legs, found no " + list);
  }
  std::vector<Transform> model;
  model_transforms(skeleton, reference, model);
  for (const Transform& t : model) rig.reference_positions.push_back(t.translation());
  const auto r = [&](int joint) { return rig.reference_positions[static_cast<std::size_t>(joint)]; };
  const Eigen::Vector3d hip_mid = (r(rig.upper_legs[0]) + r(rig.upper_legs[1])) / 2.0;
  const Eigen::Vector3d shoulder_mid = (r(rig.upper_arms[0]) + r(rig.upper_arms[1])) / 2.0;
  rig.body = body_frame(r(rig.upper_legs[0]) - r(rig.upper_legs[1]), r(rig.head) - hip_mid);
  rig.chest_frame = body_frame(r(rig.upper_arms[0]) - r(rig.upper_arms[1]), shoulder_mid - hip_mid);
  if (!finite(rig.body) || !finite(rig.chest_frame))
    throw std::invalid_argument("landmark fitting: the reference pose has no body frame (joints on top of each other)");
  std::vector<Eigen::Vector3d> sites(skeleton.end_sites().size());
  end_site_positions(skeleton, model, sites);
  for (int side = 0; side < 2; ++side) {
    const int toes = rig.toes[side];
    rig.toe_tips[side] = toes >= 0 ? r(toes) : r(rig.feet[side]);
    for (std::size_t e = 0; e < sites.size(); ++e)
      if (toes >= 0 && skeleton.end_sites()[e].parent == toes) {
        rig.toe_tips[side] = sites[e];
        rig.toe_tip_sites[side] = static_cast<int>(e);
      }
  }
  rig.leg_length = 0.0;
  for (int side = 0; side < 2; ++side)
    rig.leg_length += ((r(rig.lower_legs[side]) - r(rig.upper_legs[side])).norm() +
                       (r(rig.feet[side]) - r(rig.lower_legs[side])).norm()) /
                      2.0;
  if (!(rig.leg_length > 0.0)) throw std::invalid_argument("landmark fitting: the rig's legs have no length");
  const Eigen::Vector3d up = rig.body.col(1);
  double lowest = up.dot(r(0)), lowest_foot = up.dot(r(rig.feet[0]));
  for (const Eigen::Vector3d& p : rig.reference_positions) lowest = std::min(lowest, up.dot(p));
  for (const Eigen::Vector3d& p : sites) lowest = std::min(lowest, up.dot(p));
  for (int side = 0; side < 2; ++side) {
    lowest_foot = std::min(lowest_foot, up.dot(r(rig.feet[side])));
    if (rig.toes[side] >= 0) lowest_foot = std::min(lowest_foot, up.dot(r(rig.toes[side])));
  }
  rig.ground_offset = lowest_foot - lowest;
  rig.landmark_joint.fill(-1);
  const auto give = [&](L l, int joint) { rig.landmark_joint[at(l)] = joint; };
  give(L::left_shoulder, rig.upper_arms[0]);
  give(L::right_shoulder, rig.upper_arms[1]);
  give(L::left_elbow, rig.forearms[0]);
  give(L::right_elbow, rig.forearms[1]);
  give(L::left_wrist, rig.hands[0]);
  give(L::right_wrist, rig.hands[1]);
  give(L::left_hip, rig.upper_legs[0]);
  give(L::right_hip, rig.upper_legs[1]);
  give(L::left_knee, rig.lower_legs[0]);
  give(L::right_knee, rig.lower_legs[1]);
  give(L::left_ankle, rig.feet[0]);
  give(L::right_ankle, rig.feet[1]);
  give(L::left_foot_index, rig.toes[0]);
  give(L::right_foot_index, rig.toes[1]);
  for (HumanoidRole role : kLimbRoles) rig.limb_joints.push_back(map.joint(role));
  return rig;
}

SizedRig size_rig_to_landmarks(const LandmarkFitRig& rig, const LandmarkSequence& landmarks,
                               double rig_units_per_metre) {
  const Skeleton& s = *rig.skeleton;
  struct Bone {
    std::array<int, 2> from, to;
    std::array<L, 2> landmark_from, landmark_to;
  };
  const std::array<Bone, 4> bones = {{
      {rig.upper_arms, rig.forearms, {L::left_shoulder, L::right_shoulder}, {L::left_elbow, L::right_elbow}},
      {rig.forearms, rig.hands, {L::left_elbow, L::right_elbow}, {L::left_wrist, L::right_wrist}},
      {rig.upper_legs, rig.lower_legs, {L::left_hip, L::right_hip}, {L::left_knee, L::right_knee}},
      {rig.lower_legs, rig.feet, {L::left_knee, L::right_knee}, {L::left_ankle, L::right_ankle}},
  }};
  std::vector<Joint> joints(s.joints().begin(), s.joints().end());
  Pose reference = rig.reference;
  for (const Bone& bone : bones) {
    double length = 0.0;
    for (int side = 0; side < 2; ++side) {
      std::vector<double> lengths;
      for (const auto& frame : landmarks.frames)
        if (frame && frame->world)
          lengths.push_back(
              ((*frame->world)[at(bone.landmark_to[side])] - (*frame->world)[at(bone.landmark_from[side])])
                  .cast<double>()
                  .norm());
      if (lengths.empty()) throw std::invalid_argument("sizing a rig: expected world landmarks, found none");
      const auto middle = lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2);
      std::nth_element(lengths.begin(), middle, lengths.end());
      length += *middle * rig_units_per_metre / 2.0;
    }
    for (int side = 0; side < 2; ++side) {
      const int from = bone.from[side], to = bone.to[side];
      const double now = (rig.reference_positions[static_cast<std::size_t>(to)] -
                          rig.reference_positions[static_cast<std::size_t>(from)])
                             .norm();
      if (!(now > 0.0) || !(length > 0.0) || !std::isfinite(length))
        throw std::invalid_argument("sizing a rig: a limb bone has no length");
      int above = to;
      while (above >= 0 && above != from) above = s.joint(above).parent;
      if (above != from) throw std::invalid_argument("sizing a rig: a limb's joints are not one chain");
      for (int j = to; j != from; j = s.joint(j).parent) {
        joints[static_cast<std::size_t>(j)].offset *= length / now;
        reference.translations[static_cast<std::size_t>(j)] *= length / now;
      }
    }
  }
  SizedRig out;
  for (Joint& j : joints) out.skeleton.add_joint(std::move(j));
  for (const EndSite& e : s.end_sites()) out.skeleton.add_end_site(e);
  out.reference = std::move(reference);
  return out;
}

std::vector<Eigen::Vector3d> limb_joint_positions(const LandmarkFitRig& rig, const Pose& pose) {
  std::vector<Transform> model;
  model_transforms(*rig.skeleton, pose, model);
  std::vector<Eigen::Vector3d> out;
  for (int j : rig.limb_joints) out.push_back(model[static_cast<std::size_t>(j)].translation());
  return out;
}

bool LandmarkFitJob::validate() const {
  if (rig == nullptr || rig->skeleton == nullptr || landmarks == nullptr || output == nullptr) return false;
  const LandmarkFitOptions& o = options;
  if (!o.filter_parameters.valid() || !std::isfinite(o.min_visibility) || !(o.vertical_fov_degrees > 1.0) ||
      !(o.vertical_fov_degrees < 179.0) || !(o.image_weight >= 0.0) || !(o.image_weight <= 1.0) ||
      !(o.prior_weight >= 0.0) || !std::isfinite(o.prior_weight) || !(o.smoothness_radians >= 0.0) ||
      !std::isfinite(o.smoothness_radians) || o.prior_iterations < 0 || o.ik_iterations < 0 || !(o.tolerance >= 0.0) ||
      !std::isfinite(o.tolerance) || o.image_rounds < 1)
    return false;
  if (o.limits != nullptr && o.limits->joints.size() != static_cast<std::size_t>(rig->skeleton->joint_count()))
    return false;
  if (!(landmarks->width > 0 && landmarks->height > 0) || !(landmarks->fps >= 0.0) || !std::isfinite(landmarks->fps))
    return false;
  double last = -1.0;
  for (const auto& frame : landmarks->frames) {
    if (!frame) continue;
    if (!std::isfinite(frame->time) || !(frame->time > last) || frame->time > kMaxKeyTime) return false;
    last = frame->time;
    for (const ImageLandmark& l : frame->image)
      if (!std::isfinite(l.x) || !std::isfinite(l.y) || !std::isfinite(l.z) || !std::isfinite(l.visibility))
        return false;
    if (frame->world)
      for (const Eigen::Vector3f& p : *frame->world)
        if (!p.allFinite()) return false;
  }
  return true;
}

bool LandmarkFitJob::run() const {
  if (!validate()) return false;
  const LandmarkFitRig& r = *rig;
  const Skeleton& s = *r.skeleton;
  LandmarkSequence facing, filtered;
  const LandmarkSequence* input = landmarks;
  if (options.resolve_facing) {
    const std::vector<char> mirrored = mirrored_frames(*landmarks, options.facing);
    facing = *landmarks;
    for (std::size_t f = 0; f < mirrored.size(); ++f)
      if (mirrored[f]) facing.frames[f] = mirrored_landmarks(*facing.frames[f]);
    input = &facing;
  }
  if (options.filter) {
    LandmarkFilterJob{input, options.filter_parameters, options.min_visibility, &filtered}.run();
    input = &filtered;
  }
  const std::size_t n = input->frames.size();
  const double fps = input->fps > 0.0 ? input->fps : 30.0;
  const PinholeCamera camera{input->width, input->height, options.vertical_fov_degrees};
  LandmarkFitResult result;
  result.poses.assign(n, std::nullopt);
  result.frames.assign(n, {});
  const double person_leg = options.input == LandmarkInput::Automatic ? person_leg_length(*input) : 0.0;
  result.metres_to_rig = person_leg > 0.0 ? r.leg_length / person_leg : 0.0;

  Fitter fitter(r, options, camera);
  Eigen::Vector3d translation(0.0, 0.0, 3.0);  // metres: where the camera sees the hips until a frame says
  // Which way the limbs point in depth, chosen over the whole clip before any frame is fitted.
  std::vector<std::optional<LimbDepthFrame>> views(n);
  std::vector<std::optional<LimbDepthChoice>> choices(n);
  if (options.resolve_depth && result.metres_to_rig > 0.0) {
    Eigen::Vector3d moved = translation;
    for (std::size_t f = 0; f < n; ++f) {
      const auto& frame = input->frames[f];
      if (!frame || !frame->world) continue;
      fitter.world_landmarks(*frame, result.metres_to_rig, moved);
      fitter.world_targets(*frame);
      if (fitter.effector_count() < 4) continue;
      views[f] = fitter.limb_views(*frame);
    }
    choices = resolve_limb_depths(views, r.leg_length, options.depth);
  }
  const Pose* previous = nullptr;
  Pose pose = r.reference;
  for (std::size_t f = 0; f < n; ++f) {
    const auto& frame = input->frames[f];
    if (!frame) {
      previous = nullptr;
      continue;
    }
    LandmarkFitFrameInfo& info = result.frames[f];
    const bool world = frame->world && result.metres_to_rig > 0.0;
    const int prior_iterations = previous != nullptr ? options.prior_iterations : 4 * options.prior_iterations;
    const int ik_iterations = previous != nullptr ? options.ik_iterations : 100;
    if (world) {
      fitter.world_landmarks(*frame, result.metres_to_rig, translation);
      fitter.set_limb_choice(views[f] ? &*views[f] : nullptr, choices[f]);
      fitter.world_targets(*frame);
      if (fitter.effector_count() < 4) {
        previous = nullptr;
        continue;
      }
      if (previous == nullptr) fitter.world_start(pose);
      info.residual = fitter.solve(pose, previous, prior_iterations, ik_iterations);
    } else {
      fitter.image_rays(*frame);
      if (fitter.ray_count() < 4) {
        previous = nullptr;
        continue;
      }
      if (previous == nullptr) fitter.image_start(*frame, pose);
      fitter.hold_depth(fitter.image_depth(*frame));
      const int rounds = previous != nullptr ? options.image_rounds : 4 * options.image_rounds;
      // Within a frame's rounds the targets move as the pose does: the smoothness phase alone (where there is
      // one) follows them as well as damped least squares to each round's targets, at a fifth of the time.
      const bool smoothed = options.prior != nullptr || (previous != nullptr && options.smoothness_radians > 0.0);
      for (int round = 0; round < rounds; ++round)
        info.residual = fitter.image_round(pose, previous, prior_iterations, smoothed ? 0 : ik_iterations);
      if (!(info.residual >= 0.0)) {
        previous = nullptr;
        continue;
      }
    }
    info.found = true;
    info.world = world;
    info.reprojection_error = fitter.reprojection_error(*frame, pose);
    result.poses[f] = pose;
    previous = &*result.poses[f];
  }

  // Placement: the feet on the ground, the first fitted frame's hips over the origin.
  const Eigen::Vector3d up = r.body.col(1);
  std::vector<Transform> model;
  std::vector<double> lowest;
  std::optional<Eigen::Vector3d> first_hips;
  for (const auto& p : result.poses) {
    if (!p) continue;
    model_transforms(s, *p, model);
    double low = up.dot(model[static_cast<std::size_t>(r.feet[0])].translation());
    for (int side = 0; side < 2; ++side) {
      low = std::min(low, up.dot(model[static_cast<std::size_t>(r.feet[side])].translation()));
      if (r.toes[side] >= 0) low = std::min(low, up.dot(model[static_cast<std::size_t>(r.toes[side])].translation()));
    }
    lowest.push_back(low);
    if (!first_hips) first_hips = model[static_cast<std::size_t>(r.hips)].translation();
  }
  Eigen::Vector3d move = Eigen::Vector3d::Zero();
  if (!lowest.empty()) {
    const auto tenth = lowest.begin() + static_cast<std::ptrdiff_t>(lowest.size() / 10);
    std::nth_element(lowest.begin(), tenth, lowest.end());
    move = (r.ground_offset - *tenth) * up - (*first_hips - up.dot(*first_hips) * up);
    for (auto& p : result.poses)
      if (p)
        for (int root : s.roots()) p->translations[static_cast<std::size_t>(root)] += move;
  }
  result.model_from_camera = fitter.model_from_camera();
  result.model_from_camera.translation() += move;

  // Contacts and locked feet, per run of frames with a person.
  for (std::size_t begin = 0; begin < n;) {
    if (!result.poses[begin]) {
      ++begin;
      continue;
    }
    std::size_t end = begin;
    while (end < n && result.poses[end]) ++end;
    for (int side = 0; side < 2; ++side) {
      std::vector<Eigen::Vector3d> ankles;
      for (std::size_t f = begin; f < end; ++f) {
        model_transforms(s, *result.poses[f], model);
        ankles.push_back(model[static_cast<std::size_t>(r.feet[side])].translation());
      }
      const std::vector<char> contact = foot_contacts(ankles, up, r.leg_length, fps);
      for (std::size_t a = 0; a < contact.size();) {
        std::size_t b = a;
        while (b < contact.size() && contact[b] == contact[a]) ++b;
        if (contact[a]) {
          Eigen::Vector3d held = Eigen::Vector3d::Zero();
          for (std::size_t k = a; k < b; ++k) held += ankles[k];
          held /= static_cast<double>(b - a);
          for (std::size_t k = a; k < b; ++k) {
            result.frames[begin + k].contacts[side] = true;
            if (!options.lock_feet) continue;
            Pose& p = *result.poses[begin + k];
            model_transforms(s, p, model);
            TwoBoneIkJob{&s, r.upper_legs[side], r.lower_legs[side], r.feet[side], held, std::nullopt, 0.999, &p, model}
                .run();
          }
        }
        a = b;
      }
    }
    begin = end;
  }

  result.keys.name = "capture";
  result.keys.fps = fps;
  for (std::size_t f = 0; f < n; ++f)
    if (result.poses[f]) {
      result.keys.keys.push_back({input->frames[f]->time, *result.poses[f], KeyInterpolation::Linear, false, false});
      result.keys.length = input->frames[f]->time;
    }
  *output = std::move(result);
  return true;
}

}  // namespace marionette
