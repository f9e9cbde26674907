#pragma once
// Landmarks of a posed rig as a pose estimator that is right up to noise would report them: for evaluating the
// fitting where the true joints are known (mocap retargeted onto the built-in character), and for benchmarks.
//  - Landmarks with a joint (landmark_fit.hpp): at the joint; foot_index at the toe tip (the toes' end site).
//  - Landmarks with no joint, from the nearest joint's frame as it turns from the reference, offsets in leg
//    lengths along the body frame (left, up, forward): the ears (+-0.08, 0.10, 0), eyes, nose (0, 0.10, 0.12)
//    and mouth from the head; the heels from the feet (0, -0.06, -0.07); pinky, index and thumb 0.1 leg lengths
//    past the wrist along the forearm.
//  - World landmarks: metres, MediaPipe's axes (the camera's), the origin halfway between the hip landmarks.
//    Image landmarks: the pinhole camera's pixels, z the depth relative to the hips in pixels at the hips'
//    depth, visibility 1.
//  - Noise, Gaussian per coordinate: a fixed offset per landmark over the whole sequence (an estimator's bias)
//    and jitter drawn anew every frame.
#include <span>

#include "marionette/capture/landmark_fit.hpp"

namespace marionette {

struct SyntheticView {
  PinholeCamera camera;
  // Model space of the rig: the camera's centre and the point it looks at; its image up is the rig's up.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
};

struct SyntheticNoise {
  double world_offset_metres = 0.0, world_jitter_metres = 0.0;
  double image_offset_pixels = 0.0, image_jitter_pixels = 0.0;
  unsigned seed = 1;
};

// The view's camera coordinates (OpenCV axes, rig units) from the rig's model space.
Transform camera_from_model(const LandmarkFitRig& rig, const SyntheticView& view);

// One frame per pose, `fps` apart. `rig_units_per_metre`: 100 for a rig in centimetres. `world`: whether the
// frames carry world landmarks (false: 2D only, as COCO keypoints).
LandmarkSequence synthetic_landmarks(const LandmarkFitRig& rig, std::span<const Pose> poses, double fps,
                                     const SyntheticView& view, const SyntheticNoise& noise, double rig_units_per_metre,
                                     bool world = true);

}  // namespace marionette
