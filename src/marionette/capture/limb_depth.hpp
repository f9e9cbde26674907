#pragma once
// Depth ambiguities of one camera's view of a body, resolved over runs of frames by dynamic programming.
//
// The limbs. A bone of known length whose two ends are seen at two pixels points towards the camera or away
// from it by the depth its length leaves over its length across the image (the pixels' offset at the upper
// joint's depth: scaled orthography; none where the offset is as long as the bone or longer). The image cannot
// tell the two apart, and MediaPipe's depth on a faceless body barely can. A limb (upper arm and forearm, or
// thigh and shin) so has four readings a frame, chosen per limb over the run by a Viterbi with:
//  - the estimator's depth: each segment's change in depth against the estimator's, so that it decides where
//    it is confident (a large change in depth) and costs the same for both readings where the limb lies across
//    the image (the two readings close together);
//  - anatomy: a knee bent forwards or an elbow bent backwards (against the body's front carried by the upper
//    bone's swing from hanging) costs by how far past straight it bends;
//  - continuity: each joint's jump from the previous frame's reading (relative to the limb's root) over how far
//    a joint moves in a frame; a limb passing through the image plane changes reading for free, since its two
//    readings meet there.
// What the fit takes from the choice is each segment's depth sign (towards or away from the camera).
#include <array>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "marionette/capture/landmarks.hpp"

namespace marionette {

inline constexpr int kDepthLimbCount = 4;    // left arm, right arm, left leg, right leg
inline constexpr int kLimbReadingCount = 4;  // bit 0: the middle joint's far point, bit 1: the end joint's

// One limb in one frame; camera space (x right, y down, z forward), one length unit throughout.
struct LimbView {
  Eigen::Vector3d root = Eigen::Vector3d::Zero();  // the shoulder or hip joint, placed with the torso
  // Unit rays through the root's (shoulder, hip), the middle (elbow, knee) and the end (wrist, ankle) joints'
  // pixels.
  std::array<Eigen::Vector3d, 3> rays{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()};
  // The estimator's root, middle and end joints (only their depths count).
  std::array<Eigen::Vector3d, 3> estimate{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 2> lengths{0.0, 0.0};  // root to middle, middle to end
  // The torso the limb hangs from, columns left, up, forward: the pelvis for legs, the chest for arms.
  Eigen::Matrix3d torso = Eigen::Matrix3d::Identity();
  bool leg = false;
};

struct LimbDepthFrame {
  double time = 0.0;  // seconds
  std::array<LimbView, kDepthLimbCount> limbs;
};

// The middle and end joints of one reading.
using LimbReading = std::array<Eigen::Vector3d, 2>;
std::array<LimbReading, kLimbReadingCount> limb_readings(const LimbView& view);

struct LimbDepthOptions {
  bool anatomy = true, estimate = true, continuity = true;
  // In `scale` units (leg lengths): the estimator's error in a segment's change of depth, and a joint's typical
  // speed relative to its limb's root (per second).
  double estimate_sigma = 0.15;
  double speed_sigma = 2.0;
  // Hinges: bending the wrong way by more than the sine `hinge_tolerance` costs (excess / hinge_sigma)^2 / 2.
  double hinge_tolerance = 0.25;
  double hinge_sigma = 0.1;
};

// Each frame's chosen reading per limb (an index into limb_readings) and its segments' depth signs: +1 away
// from the camera, -1 towards it, 0 where the two readings are one (the ray misses the sphere: no choice).
struct LimbDepthChoice {
  std::array<int, kDepthLimbCount> readings{0, 0, 0, 0};
  std::array<std::array<int, 2>, kDepthLimbCount> signs{};
  std::array<LimbReading, kDepthLimbCount> joints{};  // the chosen readings' joints
};

// Runs of consecutive present frames are solved independently; `scale` the body's size (leg length).
std::vector<std::optional<LimbDepthChoice>> resolve_limb_depths(std::span<const std::optional<LimbDepthFrame>> frames,
                                                                double scale, const LimbDepthOptions& options);

// The body's front and back. On a faceless body MediaPipe now and then reads the person as facing the other way:
// its sides swapped in the image and its world landmarks turned about the vertical. The other reading of such a
// frame is its mirror image (left and right landmarks exchanged, depths negated), which looks the same in the
// image. Chosen over each run of frames by a Viterbi over the two readings: each labelled limb landmark's
// jump in the image from the previous frame (in torso lengths per 1/30 s, over `jump_sigma`), and
// `mirror_cost` for the mirrored reading, so that a run keeps the reading most of its frames have.
struct BodyFacingOptions {
  double jump_sigma = 0.35;
  double mirror_cost = 1.0;
};

// The frame mirrored as above.
LandmarkFrame mirrored_landmarks(const LandmarkFrame& frame);

// Per frame: whether its mirrored reading is the one to fit (false where the frame is empty).
std::vector<char> mirrored_frames(const LandmarkSequence& landmarks, const BodyFacingOptions& options);

}  // namespace marionette
