#pragma once
// The CPU half of character -> pose -> skinned mesh -> pixels: a character's clip sampled at a time, joint
// overrides applied, forward kinematics, each mesh's skinning matrices and, for the CPU views, its skinned
// vertices. Everything is in the file's model space; normalization() takes it to the world that is drawn.
#include <cstddef>
#include <map>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "marionette/animation/clip.hpp"
#include "marionette/animation/keys.hpp"
#include "marionette/animation/pose_keys_animation.hpp"
#include "marionette/character/character.hpp"
#include "marionette/math/euler.hpp"
#include "marionette/skinning/packed_skin.hpp"
#include "marionette/skinning/skinning_job.hpp"

namespace marionette {

// Edited joints: each replaces its sampled local rotation with these Euler angles (degrees, in the joint's
// editing_order, declared in channel_layout.hpp), while the other joints play the clip.
using JointOverrides = std::map<int, Eigen::Vector3d>;

struct PoseRequest {
  int clip = 0;  // ignored when the character has no clips: then the rest pose
  double time = 0.0;
  WrapMode wrap = WrapMode::Loop;
  // The skin as it was bound: every joint at B_i, so every skinning matrix is the identity. Ignores the clip
  // and the overrides.
  bool bind_pose = false;
  const JointOverrides* overrides = nullptr;
  // Keys laid on the character: while there are any they drive the pose instead of the clip (the overrides
  // still apply on top).
  const RawPoseKeys* keys = nullptr;
  // A whole pose given by the caller (local, roots in model space: a motion-matching character's, say): it
  // replaces the clip and the keys while set (the overrides still apply on top).
  const Pose* pose = nullptr;
};

class AnimatedCharacter {
 public:
  // Poses the first frame of the first clip (the rest pose without clips), or `framing` where given, for the
  // bounds and the normalisation.
  explicit AnimatedCharacter(Character character, const Pose* framing = nullptr);
  // The clip players point into the character: it stays where it is.
  AnimatedCharacter(const AnimatedCharacter&) = delete;
  AnimatedCharacter& operator=(const AnimatedCharacter&) = delete;

  const Character& character() const { return character_; }
  const Skeleton& skeleton() const { return character_.skeleton; }
  std::span<const SkinnedMesh> meshes() const { return character_.meshes; }
  std::size_t vertex_count() const;
  double clip_duration(int clip) const;  // 0 without clips

  // Model to world, as `marionette pose --normalized` does it for the first frame, but for the bounds of the
  // skin as well as the skeleton: a power-of-ten scale, centred on x and z, standing on y = 0.
  const Transform& normalization() const { return normalization_; }
  // The first frame's skeleton and skin in the world.
  const Eigen::AlignedBox3d& world_bounds() const { return world_bounds_; }
  // What a camera frames: world_bounds() carried horizontally with the root to where it is now.
  Eigen::AlignedBox3d framing_bounds() const;

  void update(const PoseRequest& request);
  // Skins every mesh on the CPU with the current skinning matrices; returns the seconds it took.
  double skin_on_cpu(SkinningMethod method);

  const Pose& pose() const { return pose_; }
  Eigen::Vector3d local_euler_degrees(int joint) const;
  std::span<const Transform> model() const { return model_; }  // joint to model, per joint
  // The first root joint in the world, which a camera can follow.
  Eigen::Vector3d world_root() const;
  std::span<const Eigen::Vector3d> end_sites() const { return end_sites_; }
  std::span<const Transform> skinning_matrices(std::size_t mesh) const { return skins_[mesh].matrices; }
  std::span<const Eigen::Vector3f> cpu_positions(std::size_t mesh) const { return skins_[mesh].positions; }
  std::span<const Eigen::Vector3f> cpu_normals(std::size_t mesh) const { return skins_[mesh].normals; }

 private:
  struct Skin {
    PackedSkin packed;
    std::vector<Transform> matrices;  // M_i = T_i B_i^-1
    std::vector<Eigen::Vector3f> positions, normals;
  };

  Character character_;
  std::vector<ClipPlayer> players_;
  // The runtime form of the last keys requested, rebuilt only when they play differently.
  RawPoseKeys built_keys_;
  PoseKeysAnimation keys_animation_;
  Pose pose_;
  std::vector<Transform> model_;
  std::vector<Eigen::Vector3d> end_sites_;
  std::vector<Skin> skins_;
  Transform normalization_ = Transform::Identity();
  Eigen::AlignedBox3d world_bounds_;
  Eigen::Vector3d first_root_ = Eigen::Vector3d::Zero();  // world_root() in the first frame
};

}  // namespace marionette
