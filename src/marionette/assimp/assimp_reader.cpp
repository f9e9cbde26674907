#include "marionette/assimp/assimp_reader.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <optional>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>

#include "marionette/assimp/assimp_scene_wire.hpp"
#include "marionette/io/child_process.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/imported_mesh.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/unique_names.hpp"
#include "marionette/math/decompose.hpp"
#include "marionette/skeleton/bind_pose.hpp"

namespace marionette {
namespace {

// - Triangulate: polygons (FBX quads and n-gons, COLLADA <polylist>) become the triangles SkinnedMesh holds.
// - JoinIdenticalVertices: FBX stores attributes per face corner, so without it each triangle has three
//   vertices of its own (arnaud.fbx: 20010 instead of 3748); joining equal ones (position, normal, uv and
//   weights alike) restores the shared vertices that smooth normals and skinning need.
// - ValidateDataStructure: assimp checks its indices and counts, so a broken file fails with its message
//   before any of it is read here.
// Left out on purpose: LimitBoneWeights (it keeps 4 influences; set_influences keeps the 8 heaviest),
// GenNormals / GenSmoothNormals (validate_skinned_mesh computes area-weighted normals where a file has none),
// GlobalScale (units as the file gives them), PreTransformVertices, OptimizeGraph and OptimizeMeshes (they
// flatten or merge the node hierarchy that is the skeleton), MakeLeftHanded, FlipUVs and FlipWindingOrder
// (the file's conventions are kept), PopulateArmatureData (bones are found by name, as assimp does).
constexpr unsigned kPostProcess =
    aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_ValidateDataStructure;

// assimp's documented default for files that give no tick rate.
constexpr double kDefaultTicksPerSecond = 25.0;
// Relative error of a node matrix as TRS above which it shears (float matrices that are TRS give ~1e-7).
constexpr double kShearTolerance = 1e-4;

struct Format {
  std::string_view extension;
  std::string_view description;  // for "expected ... file"
};
constexpr std::array kFormats = {Format{".fbx", "an FBX"}, Format{".dae", "a COLLADA"}};

std::string_view describe_format(const std::filesystem::path& path) {
  const std::string ext = lowercase_extension(path);
  for (const Format& f : kFormats)
    if (f.extension == ext) return f.description;
  return "a";
}

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c) e(r, c) = static_cast<double>(m[r][c]);
  return e;
}

Transform to_transform(const aiMatrix4x4& m) {
  Transform t;
  t.matrix() = to_eigen(m).topRows<3>();
  return t;
}

Eigen::Vector3d to_eigen(const aiVector3D& v) { return {v.x, v.y, v.z}; }

RawTrack<Eigen::Vector3d> vector_track(const aiVectorKey* keys, unsigned count, double ticks_per_second) {
  RawTrack<Eigen::Vector3d> track;
  for (unsigned k = 0; k < count; ++k) {
    track.times.push_back(keys[k].mTime / ticks_per_second);
    track.values.push_back(to_eigen(keys[k].mValue));
  }
  return track;
}

RawTrack<Eigen::Quaterniond> rotation_track(const aiQuatKey* keys, unsigned count, double ticks_per_second) {
  RawTrack<Eigen::Quaterniond> track;
  for (unsigned k = 0; k < count; ++k) {
    const aiQuaternion& q = keys[k].mValue;
    track.times.push_back(keys[k].mTime / ticks_per_second);
    track.values.push_back(Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized());
  }
  return track;
}

template <class V>
double last_key_time(const RawTrack<V>& track) {
  return track.empty() ? 0.0 : track.times.back();
}

// A node in depth-first order with the joint index of its parent.
struct OrderedNode {
  const aiNode* node;
  int parent;
};

std::vector<OrderedNode> nodes_depth_first(const aiNode& root) {
  std::vector<OrderedNode> order;
  std::vector<OrderedNode> stack = {{&root, -1}};
  while (!stack.empty()) {
    const OrderedNode item = stack.back();
    stack.pop_back();
    const int index = static_cast<int>(order.size());
    order.push_back(item);
    // Reversed, so that children come out in the file's order.
    for (unsigned c = item.node->mNumChildren; c-- > 0;) stack.push_back({item.node->mChildren[c], index});
  }
  return order;
}

class SceneReader {
 public:
  SceneReader(const aiScene& scene, std::string file) : scene_(scene), file_(std::move(file)) {}

  AssimpScene read() {
    read_skeleton();
    read_meshes();
    for (unsigned a = 0; a < scene_.mNumAnimations; ++a) out_.clips.push_back(read_animation(a));
    read_unit_scale();
    if (scene_.mFlags & AI_SCENE_FLAGS_VALIDATION_WARNING)
      warn("assimp's validation found problems it could repair or ignore");
    return std::move(out_);
  }

 private:
  void warn(std::string_view message) { out_.warnings.push_back(fmt::format("{}: warning: {}", file_, message)); }
  [[noreturn]] void fail(std::string_view expected, std::string_view found) const {
    throw InputError(fmt::format("{}: expected {}, found {}", file_, expected, found));
  }

  // The joint of the first node (depth first) with this name, as assimp resolves bone and channel names.
  std::optional<int> joint_named(const aiString& name) const {
    const auto it = first_joint_named_.find(name.C_Str());
    if (it == first_joint_named_.end()) return std::nullopt;
    return it->second;
  }

  void read_skeleton() {
    nodes_ = nodes_depth_first(*scene_.mRootNode);
    for (const OrderedNode& item : nodes_) {
      const std::string name = item.node->mName.C_Str();
      const TrsDecomposition trs = decompose_affine(to_eigen(item.node->mTransformation));
      if (trs.residual > kShearTolerance)
        warn(
            fmt::format("node \"{}\" has a shearing transform ({:.2g} off as translation, rotation and scale); "
                        "its rest transform leaves the shear out",
                        name, trs.residual));
      Joint joint;
      joint.name = unique_name(name);
      joint.parent = item.parent;
      joint.offset = trs.translation;
      joint.rest_rotation = trs.rotation;
      joint.rest_scale = trs.scale;
      first_joint_named_.emplace(name, out_.skeleton.add_joint(std::move(joint)));
    }
    // Joints that no bone of a mesh binds keep their rest pose as the bind pose.
    inverse_rest_ = rest_pose_inverse_binds(out_.skeleton);
  }

  std::string unique_name(const std::string& name) {
    std::string unique = names_.take(name);
    if (unique != name) warn(fmt::format("node name \"{}\" repeats; renamed \"{}\"", name, unique));
    return unique;
  }

  void read_meshes() {
    std::vector<bool> skin_read(scene_.mNumMeshes, false);
    for (int j = 0; j < static_cast<int>(nodes_.size()); ++j) {
      const aiNode& node = *nodes_[j].node;
      for (unsigned k = 0; k < node.mNumMeshes; ++k) {
        const unsigned m = node.mMeshes[k];
        const aiMesh& mesh = *scene_.mMeshes[m];
        // A skin does not depend on the node that instances it; a rigid mesh follows each of its nodes.
        if (mesh.HasBones()) {
          if (skin_read[m]) continue;
          skin_read[m] = true;
        }
        out_.meshes.push_back(read_mesh(mesh, j));
      }
    }
  }

  SkinnedMesh read_mesh(const aiMesh& mesh, int node_joint) {
    SkinnedMesh out;
    out.name = mesh.mName.length > 0 ? mesh.mName.C_Str() : fmt::format("mesh {}", out_.meshes.size());
    const unsigned n = mesh.mNumVertices;
    for (unsigned v = 0; v < n; ++v) out.positions.push_back(to_eigen(mesh.mVertices[v]).cast<float>());
    if (mesh.HasNormals())
      for (unsigned v = 0; v < n; ++v) out.normals.push_back(to_eigen(mesh.mNormals[v]).cast<float>());
    if (mesh.HasTextureCoords(0))
      for (unsigned v = 0; v < n; ++v) out.uvs.emplace_back(mesh.mTextureCoords[0][v].x, mesh.mTextureCoords[0][v].y);
    std::size_t dropped = 0;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices == 3)
        out.triangles.push_back({face.mIndices[0], face.mIndices[1], face.mIndices[2]});
      else
        ++dropped;
    }
    if (dropped > 0) warn(fmt::format("mesh \"{}\": left out {} faces that are points or lines", out.name, dropped));

    out.inverse_bind = inverse_rest_;
    std::vector<bool> bound(out.inverse_bind.size(), false);
    std::vector<std::vector<Influence>> influences(n);
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
      const aiBone& bone = *mesh.mBones[b];
      const std::optional<int> joint = joint_named(bone.mName);
      if (!joint)
        fail(fmt::format("a node for bone \"{}\" of mesh \"{}\"", bone.mName.C_Str(), out.name), "none of that name");
      out.inverse_bind[*joint] = to_transform(bone.mOffsetMatrix);
      bound[*joint] = true;
      for (unsigned w = 0; w < bone.mNumWeights; ++w) {
        const aiVertexWeight& weight = bone.mWeights[w];
        if (weight.mVertexId >= n)
          fail(fmt::format("vertex indices below {} in the weights of bone \"{}\"", n, bone.mName.C_Str()),
               fmt::format("{}", weight.mVertexId));
        influences[weight.mVertexId].push_back({*joint, weight.mWeight});
      }
    }
    std::size_t rigid = 0;
    for (std::vector<Influence>& list : influences)
      if (list.empty()) {
        list.push_back({node_joint, 1.0f});
        ++rigid;
      }
    if (rigid > 0 && !bound[node_joint]) out.inverse_bind[node_joint] = Transform::Identity();
    if (rigid > 0 && mesh.HasBones())
      warn(fmt::format("mesh \"{}\": {} vertices have no weights; they follow node \"{}\" rigidly", out.name, rigid,
                       out_.skeleton.joint(node_joint).name));
    finish_imported_mesh(out, influences, file_, out_.warnings);
    return out;
  }

  RawTrackClip read_animation(unsigned index) {
    const aiAnimation& anim = *scene_.mAnimations[index];
    RawTrackClip clip;
    clip.name = anim.mName.length > 0 ? anim.mName.C_Str() : fmt::format("animation {}", index);
    const double tps = anim.mTicksPerSecond > 0.0 ? anim.mTicksPerSecond : kDefaultTicksPerSecond;
    clip.joints.resize(out_.skeleton.joint_count());
    clip.duration = anim.mDuration / tps;
    bool extrapolates = false;
    for (unsigned c = 0; c < anim.mNumChannels; ++c) {
      const aiNodeAnim& channel = *anim.mChannels[c];
      const std::optional<int> joint = joint_named(channel.mNodeName);
      if (!joint) {
        warn(fmt::format("animation \"{}\" moves \"{}\", which is no node; left out", clip.name,
                         channel.mNodeName.C_Str()));
        continue;
      }
      RawJointTracks& tracks = clip.joints[*joint];
      tracks.translation = vector_track(channel.mPositionKeys, channel.mNumPositionKeys, tps);
      tracks.rotation = rotation_track(channel.mRotationKeys, channel.mNumRotationKeys, tps);
      tracks.scale = vector_track(channel.mScalingKeys, channel.mNumScalingKeys, tps);
      clip.duration = std::max({clip.duration, last_key_time(tracks.translation), last_key_time(tracks.rotation),
                                last_key_time(tracks.scale)});
      for (const aiAnimBehaviour b : {channel.mPreState, channel.mPostState})
        extrapolates = extrapolates || b == aiAnimBehaviour_LINEAR || b == aiAnimBehaviour_REPEAT;
    }
    if (extrapolates)
      warn(fmt::format("animation \"{}\" asks for linear or repeating extrapolation; its tracks hold their end keys",
                       clip.name));
    if (anim.mNumMeshChannels > 0 || anim.mNumMorphMeshChannels > 0)
      warn(fmt::format("animation \"{}\": mesh and morph channels left out", clip.name));
    const std::string problem = validate_track_clip(clip, out_.skeleton.joint_count());
    if (!problem.empty()) fail("animation keys with finite values in time order", problem);
    return clip;
  }

  void read_unit_scale() {
    if (scene_.mMetaData == nullptr) return;
    // FBX stores it as a float or a double depending on the exporter's SDK.
    float f = 0.0f;
    double d = 0.0;
    if (scene_.mMetaData->Get("UnitScaleFactor", f))
      out_.unit_scale_factor = f;
    else if (scene_.mMetaData->Get("UnitScaleFactor", d))
      out_.unit_scale_factor = d;
  }

  const aiScene& scene_;
  std::string file_;
  AssimpScene out_;
  std::vector<OrderedNode> nodes_;                          // joint j is nodes_[j]
  std::unordered_map<std::string, int> first_joint_named_;  // by assimp's name, before renaming
  std::vector<Transform> inverse_rest_;                     // per joint, from the rest pose
  UniqueNames names_;                                       // the joints'
};

}  // namespace

bool is_assimp_extension(std::string_view extension) {
  return std::any_of(kFormats.begin(), kFormats.end(), [&](const Format& f) { return f.extension == extension; });
}

AssimpScene import_assimp_in_process(const std::filesystem::path& path) {
  const std::string file = path.string();
  Assimp::Importer importer;
  // Pivots, offsets and pre/post-rotations evaluated into one node per FBX model (see the header).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
  const aiScene* scene = importer.ReadFile(file, kPostProcess);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string message = importer.GetErrorString();
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
    throw InputError(fmt::format("{}: expected {} file that assimp can import, found the error \"{}\"", file,
                                 describe_format(path), message));
  }
  return SceneReader(*scene, file).read();
}

AssimpScene read_assimp(const std::filesystem::path& path, const ChildLimits& limits) {
  const std::string file = path.string();
  // A missing, unreadable or non-regular file (a FIFO would block assimp's open) fails here with the usual
  // message.
  require_readable_file(path);
  // The child's reply: a tag, then the scene or the message of the InputError it threw.
  constexpr char kScene = 'S', kError = 'E';
  const ChildOutcome outcome = run_in_child(
      [&](std::string& reply) {
        try {
          reply = kScene + encode_assimp_scene(import_assimp_in_process(path));
        } catch (const InputError& e) {
          reply = kError + std::string(e.what());
        }
      },
      limits);
  if (outcome.end != ChildOutcome::End::Replied)
    throw InputError(fmt::format("{}: expected {} file that assimp can import, found {}", file, describe_format(path),
                                 outcome.describe(limits)));
  const std::string_view reply = outcome.reply;
  if (reply.starts_with(kError)) throw InputError(std::string(reply.substr(1)));
  return decode_assimp_scene(reply.starts_with(kScene) ? reply.substr(1) : reply, file);
}

}  // namespace marionette
