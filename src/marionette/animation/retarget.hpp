#pragma once
// Playing a clip made for one skeleton on another whose joints have the same names: an animation-only file
// (walk.fbx) on the skinned character it was made for (arnaud.fbx), or BVH motion on a mesh of its rig.
#include "marionette/animation/clip.hpp"
#include "marionette/animation/raw_track_clip.hpp"
#include "marionette/skeleton/skeleton.hpp"

namespace marionette {

// A channel clip as keyframe tracks on its skeleton, one key per frame, LINEAR (shortest-path slerp between
// frames, as ClipPlayer plays channel clips): rotation tracks for the joints with rotation channels,
// translation tracks for those with position channels in the clip's layout (the others keep their OFFSET).
// Throws std::invalid_argument when the layout does not fit the skeleton.
RawTrackClip tracks_from_channels(const Skeleton& skeleton, const ChannelClip& clip);

struct RetargetedClip {
  RawTrackClip clip;
  int matched_joints = 0;  // target joints that found a source joint of their name
};

// `clip`, made for `source`, on `target` by joint name: each target joint gets the tracks of the source
// joint of its name as they are (rotation, translation and scale relative to the parent, with no rest-pose
// compensation: the two skeletons must share joint frames, as exports of one rig do). A target joint with
// no namesake, or whose namesake has no track of a kind, keeps its own rest value there. Throws
// std::invalid_argument when the clip does not fit `source`.
RetargetedClip retarget_clip_by_name(const Skeleton& source, const Clip& clip, const Skeleton& target);

}  // namespace marionette
