#include "marionette/playback/animated_character.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skeleton/normalization.hpp"

namespace marionette {

AnimatedCharacter::AnimatedCharacter(Character character, const Pose* framing)
    : character_(std::move(character)),
      pose_(character_.skeleton.joint_count()),
      model_(character_.skeleton.joint_count()),
      end_sites_(character_.skeleton.end_sites().size()) {
  for (const Clip& clip : character_.clips) players_.emplace_back(character_.skeleton, clip);
  for (const SkinnedMesh& mesh : character_.meshes)
    skins_.push_back({PackedSkin(mesh), std::vector<Transform>(mesh.joint_count()),
                      std::vector<Eigen::Vector3f>(mesh.vertex_count()),
                      std::vector<Eigen::Vector3f>(mesh.vertex_count())});
  PoseRequest first;
  first.pose = framing;
  update(first);
  skin_on_cpu(SkinningMethod::Linear);
  Eigen::AlignedBox3d bounds = skeleton_bounds(skeleton(), model_);
  for (const Skin& skin : skins_)
    for (const Eigen::Vector3f& p : skin.positions) bounds.extend(p.cast<double>());
  normalization_ = normalization_transform(bounds);
  world_bounds_ = bounds.isEmpty() ? Eigen::AlignedBox3d(Eigen::Vector3d::Zero()) : bounds.transformed(normalization_);
  first_root_ = world_root();
}

Eigen::AlignedBox3d AnimatedCharacter::framing_bounds() const {
  Eigen::Vector3d shift = world_root() - first_root_;
  shift.y() = 0.0;
  return world_bounds_.translated(shift);
}

std::size_t AnimatedCharacter::vertex_count() const {
  std::size_t n = 0;
  for (const SkinnedMesh& mesh : meshes()) n += mesh.vertex_count();
  return n;
}

double AnimatedCharacter::clip_duration(int clip) const {
  return clip >= 0 && clip < static_cast<int>(players_.size()) ? players_[clip].duration() : 0.0;
}

void AnimatedCharacter::update(const PoseRequest& request) {
  const Skeleton& s = skeleton();
  if (request.bind_pose && !skins_.empty()) {
    // B_i from the first mesh's inverse binds.
    const std::span<const Transform> inverse_bind = meshes()[0].inverse_bind;
    for (int j = 0; j < s.joint_count(); ++j) model_[j] = inverse_bind[j].inverse();
  } else {
    pose_ = rest_pose(s);
    if (request.pose != nullptr && request.pose->joint_count() == s.joint_count()) {
      pose_ = *request.pose;
    } else if (request.keys != nullptr && !request.keys->keys.empty()) {
      if (!same_motion(*request.keys, built_keys_)) {
        keys_animation_ = PoseKeysBuilder{}(s, *request.keys);
        built_keys_ = *request.keys;
      }
      PoseKeysSamplingJob{&keys_animation_, request.time, &pose_}.run();
    } else if (request.clip >= 0 && request.clip < static_cast<int>(players_.size()))
      players_[request.clip].sample(request.time, request.wrap, pose_);
    if (request.overrides != nullptr)
      for (const auto& [joint, degrees] : *request.overrides)
        pose_.rotations[joint] =
            euler_to_quaternion(degrees * kDegreesToRadians, editing_order(character_.layout(), joint));
    LocalToModelJob{&s, &pose_, Transform::Identity(), model_}.run();
  }
  end_site_positions(s, model_, end_sites_);
  for (std::size_t m = 0; m < skins_.size(); ++m)
    SkinningMatricesJob{model_, meshes()[m].inverse_bind, skins_[m].matrices}.run();
}

double AnimatedCharacter::skin_on_cpu(SkinningMethod method) {
  static const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const auto start = std::chrono::steady_clock::now();
  for (Skin& skin : skins_)
    SkinningJob{method, skin.matrices, &skin.packed, skin.positions, skin.normals, threads}.run();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Eigen::Vector3d AnimatedCharacter::world_root() const {
  return model_.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(normalization_ * model_[0].translation());
}

Eigen::Vector3d AnimatedCharacter::local_euler_degrees(int joint) const {
  return quaternion_to_euler(pose_.rotations[joint], editing_order(character_.layout(), joint)) / kDegreesToRadians;
}

}  // namespace marionette
