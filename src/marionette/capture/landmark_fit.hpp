#pragma once
// Body landmarks fitted onto a skeleton: a pose per frame of any humanoid rig (through its humanoid map), with
// the rig's own bone lengths, a pose prior and joint limits where given, root motion from the image and the
// camera, and the feet locked while they are on the ground.
//
//  - Landmarks to joints: shoulders, elbows, wrists give the upper arms, forearms and hands; hips, knees, ankles
//    the upper legs, lower legs and feet; foot_index the toes (the rig's toe tip: the toes' end site); the ears'
//    midpoint the head; the pelvis (hip landmarks, their midpoint and the line to the shoulders' midpoint) the
//    hips and upper legs as a rigid frame, placed as the rig's are in its reference; the shoulders' frame
//    likewise the chest. Nose, eyes, mouth, heels and the hands' fingers give no joint.
//  - Axes: MediaPipe's world and camera axes (x right, y down, z away from the camera) turned so that y is up
//    and a person facing the camera faces the rig's forward (the rig's left = image right, up = -y, forward =
//    -z): model = B (diag(1, -1, -1) s p_camera) + o, B the rig's body frame (left, up, forward) in its
//    reference, s metres to rig units, o the placement below.
//  - World landmarks (metres): s = the rig's leg length over the person's (the median over the clip). The
//    camera-space translation t of the hip-centred world landmarks is the linear least-squares fit of
//    (world + t) projected onto the image landmarks, so the root moves as the person does in front of the
//    camera, not only hip-centred; each seen limb landmark then moves part of the way (image_weight) onto its
//    pixel's ray at its depth. Before any frame is fitted, frames read facing the wrong way are mirrored back
//    and each limb segment's depth sign is chosen over the clip (limb_depth.hpp; LandmarkFitOptions'
//    resolve_facing, resolve_depth). The targets keep each landmark bone's direction (with that sign) and take
//    the rig's length: elbow = shoulder + |upper arm| dir(elbow - shoulder) and so on out from the pelvis, for
//    hidden joints too (the world landmarks are the estimator's guess of the whole body).
//  - 2D-only landmarks (COCO-17, OpenPose): each landmark's camera ray through a pinhole camera; rounds of
//    "move the body along the rays (the translation minimising the joints' squared distances to their rays,
//    a 3 x 3 linear solve), each target the point of its ray nearest the joint, IK" from the previous frame's
//    pose (the first frame: the reference pose facing the camera, or away where left and right are swapped in
//    the image, at the depth its size in the image gives). Depth comes from the rig's bone lengths, so the
//    body is as far as a person of the rig's size would be.
//  - IK: IkSolveJob from the previous frame's pose, with the pose prior (optional) plus a smoothness term
//    (each joint's turn from the previous frame's rotation) and joint limits (optional), then damped least
//    squares to the targets within `tolerance`.
//  - Placement o: ground = the low tenth over the clip of the lowest foot joint's height (minus its height over
//    the rig's lowest point in the reference), so that the feet stand on y = 0 along the rig's up; the first
//    fitted frame's hips are over the origin.
//  - Feet: contacts by foot_contacts (retarget_clip.hpp: the feet's height and speed) on each run of frames
//    with a person; during a contact the foot is held at its mean position over the contact by TwoBoneIkJob.
// Frames with no person (or fewer than 4 landmarks that give joints above min_visibility) get no pose.
#include <array>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "marionette/animation/keys.hpp"
#include "marionette/capture/landmarks.hpp"
#include "marionette/capture/limb_depth.hpp"
#include "marionette/capture/one_euro_filter.hpp"
#include "marionette/ik/ik_pose_prior.hpp"
#include "marionette/ik/joint_limits.hpp"
#include "marionette/math/transform.hpp"
#include "marionette/retarget/humanoid_map.hpp"
#include "marionette/skeleton/channel_layout.hpp"
#include "marionette/skeleton/pose.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

// A pinhole camera with OpenCV's axes (x right, y down, z forward), the principal point at the image centre.
inline constexpr double kDefaultVerticalFovDegrees = 55.0;
struct PinholeCamera {
  int width = 0, height = 0;
  double vertical_fov_degrees = kDefaultVerticalFovDegrees;

  double focal() const;  // pixels
  Eigen::Vector2d project(const Eigen::Vector3d& camera_point) const;
  Eigen::Vector3d ray(double x, double y) const;  // unit, through pixel (x, y)
};

// The 12 limb joints pose estimation measures: shoulders (upper arms), elbows (forearms), wrists (hands), hips
// (upper legs), knees (lower legs), ankles (feet), left then right.
inline constexpr std::array<HumanoidRole, 12> kLimbRoles = {
    HumanoidRole::LeftUpperArm, HumanoidRole::RightUpperArm, HumanoidRole::LeftForearm,  HumanoidRole::RightForearm,
    HumanoidRole::LeftHand,     HumanoidRole::RightHand,     HumanoidRole::LeftUpperLeg, HumanoidRole::RightUpperLeg,
    HumanoidRole::LeftLowerLeg, HumanoidRole::RightLowerLeg, HumanoidRole::LeftFoot,     HumanoidRole::RightFoot};

// A target skeleton as fitting sees it, built once (build_landmark_fit_rig); the skeleton and layout must
// outlive it.
struct LandmarkFitRig {
  const Skeleton* skeleton = nullptr;
  const ChannelLayout* layout = nullptr;
  HumanoidMap map;
  Pose reference;
  std::vector<Eigen::Vector3d> reference_positions;  // model space, per joint
  // Per landmark: the joint whose position it gives, or -1.
  std::array<int, kBodyLandmarkCount> landmark_joint{};
  int hips = -1, chest = -1, head = -1;
  std::array<int, 2> upper_legs{-1, -1}, lower_legs{-1, -1}, feet{-1, -1}, toes{-1, -1};
  std::array<int, 2> upper_arms{-1, -1}, forearms{-1, -1}, hands{-1, -1};
  std::array<Eigen::Vector3d, 2> toe_tips{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // reference
  std::array<int, 2> toe_tip_sites{-1, -1};  // the end sites that are the toe tips, or -1 (then the toes joint)
  Eigen::Matrix3d body = Eigen::Matrix3d::Identity();         // columns: left, up, forward, in the reference
  Eigen::Matrix3d chest_frame = Eigen::Matrix3d::Identity();  // the shoulders' frame (left, up, forward)
  double leg_length = 0.0;                                    // upper leg + lower leg, the mean of both sides
  double ground_offset = 0.0;    // the lowest foot joint's height over the lowest joint, in the reference
  std::vector<int> limb_joints;  // the kLimbRoles' joints
};

// Throws std::invalid_argument (naming the roles) when the map misses hips, spine, head or a limb's upper,
// middle or end joint, or does not fit the skeleton.
LandmarkFitRig build_landmark_fit_rig(const Skeleton& skeleton, const ChannelLayout* layout, const HumanoidMap& map,
                                      const Pose& reference);

enum class LandmarkInput {
  Automatic,  // world landmarks where a frame has them, else the 2D fit
  Image,      // the 2D fit even where world landmarks exist (evaluation)
};

struct LandmarkFitOptions {
  LandmarkInput input = LandmarkInput::Automatic;
  bool filter = true;  // the One Euro filter on the landmarks before fitting
  OneEuroParameters filter_parameters;
  // Landmarks less visible than this give no 2D target, no ray and no share in the camera translation (the
  // world landmarks of the torso and limbs give targets whatever the visibility: MediaPipe gives them for the
  // whole body).
  float min_visibility = 0.5f;
  double vertical_fov_degrees = kDefaultVerticalFovDegrees;
  // World landmarks: how far each seen joint's landmark moves across the image onto its pixel's ray (at the
  // depth the world landmark gives), from 0 (the world landmark as it is) to 1 (onto the ray). Across the image
  // MediaPipe's image landmarks and its world landmarks err about alike (renders of the built-in character, full
  // model: 9 and 12 px from the truth; its depth is far worse): 0.5 trusts the two alike.
  double image_weight = 0.5;
  // World landmarks: which way each limb segment points in depth (towards the camera or away), chosen over the
  // run of frames (limb_depth.hpp: the estimator's depth, anatomy, continuity); the segments keep the world
  // landmarks' directions but take the chosen sign. False: the world landmarks as they are.
  bool resolve_depth = true;
  LimbDepthOptions depth;
  // Frames the estimator read facing the wrong way mirrored back (mirrored_frames), before the filter.
  bool resolve_facing = true;
  BodyFacingOptions facing;
  const IkPosePrior* prior = nullptr;  // e.g. make_style_prior(...) with the built-in walk; optional
  double prior_weight = 1.0;
  const JointLimits* limits = nullptr;  // one per joint, optional
  // A joint turning this many radians from the previous frame costs as much as an effector off its target by
  // 1% of the reach (IkOptions::constraint_scale); 0: no smoothness term.
  double smoothness_radians = 0.1;
  int prior_iterations = 8;  // the prior and smoothness phase of each solve (IkOptions::prior_iterations)
  int ik_iterations = 20;    // the damped least squares after it
  double tolerance = 0.005;  // leg lengths: how close the targets are met
  int image_rounds = 2;      // rounds of the 2D fit per frame (the first frame of a run: 4x as many)
  bool lock_feet = true;
};

struct LandmarkFitFrameInfo {
  bool found = false;
  std::array<bool, 2> contacts{false, false};  // left, right foot
  double residual = 0.0;  // rig units: the targets' mean distance from their joints (2D: the joints' from rays)
  double reprojection_error = 0.0;  // pixels: the fitted joints' mean distance from their image landmarks
  bool world = false;               // fitted from world landmarks (else 2D only)
};

struct LandmarkFitResult {
  std::vector<std::optional<Pose>> poses;  // one per input frame
  std::vector<LandmarkFitFrameInfo> frames;
  RawPoseKeys keys;  // one linear key per fitted frame, for write_motion_file
  // Camera coordinates (OpenCV axes, rig units) to the poses' model space; and metres to rig units for world
  // landmarks (0 where the fit was 2D only).
  Transform model_from_camera = Transform::Identity();
  double metres_to_rig = 0.0;
};

struct LandmarkFitJob {
  const LandmarkFitRig* rig = nullptr;
  const LandmarkSequence* landmarks = nullptr;
  LandmarkFitOptions options;
  LandmarkFitResult* output = nullptr;

  // Rig and output given, a positive image size, finite landmarks, frame times increasing, options in range.
  bool validate() const;
  // Returns false, writing nothing, when validate() fails.
  bool run() const;
};

// A rig sized to the person instead (the clip's median lengths): the target's skeleton and reference pose with the
// upper and lower arms and legs scaled, both sides alike, to the median over the clip's frames of the world
// landmarks' shoulder-elbow, elbow-wrist, hip-knee and knee-ankle distances (the mean of the two sides), times
// `rig_units_per_metre`; every joint on the path from a bone's first joint to its last (twist joints too) is
// scaled by the same factor. Build a LandmarkFitRig on the result (which must outlive it) to fit with those
// lengths. Throws std::invalid_argument where no frame has world landmarks or the rig's bone has no length.
struct SizedRig {
  Skeleton skeleton;
  Pose reference;
};
SizedRig size_rig_to_landmarks(const LandmarkFitRig& rig, const LandmarkSequence& landmarks,
                               double rig_units_per_metre);

// The model-space positions of the rig's limb joints (rig.limb_joints order) in `pose`.
std::vector<Eigen::Vector3d> limb_joint_positions(const LandmarkFitRig& rig, const Pose& pose);

}  // namespace marionette
