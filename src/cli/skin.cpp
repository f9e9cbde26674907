// `marionette skin`: every skinned mesh of a character posed at one time, written as OBJ, PLY or raw float32.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/animation/clip.hpp"
#include "marionette/io/file.hpp"
#include "marionette/playback/animated_character.hpp"

namespace marionette::cli {
namespace {

struct SkinOptions {
  std::string spec;
  std::string clip;
  std::string clip_file;
  std::optional<double> time;  // exactly one of these two
  std::optional<double> frame;
  std::string method = "lbs";
  std::string out;
};

double clip_time(const Clip& clip, const SkinOptions& o) {
  if (o.time) return *o.time;
  const ChannelClip* channels = clip.channels();
  return *o.frame * (channels ? channels->frame_time : 1.0 / kKeyframedClipFps);
}

// Each mesh's world positions as little-endian float32 x y z, meshes in order.
std::string f32_bytes(const AnimatedCharacter& skinned) {
  std::string out;
  for (std::size_t m = 0; m < skinned.meshes().size(); ++m)
    for (const Eigen::Vector3f& p : skinned.cpu_positions(m))
      out.append(reinterpret_cast<const char*>(p.data()), 3 * sizeof(float));
  return out;
}

std::string obj_text(const AnimatedCharacter& skinned) {
  std::string out = fmt::format("# marionette skin {}\n", skinned.character().source);
  std::size_t base = 1;  // OBJ indices count from 1 across the file
  for (std::size_t m = 0; m < skinned.meshes().size(); ++m) {
    out += fmt::format("o {}\n", skinned.meshes()[m].name);
    for (const Eigen::Vector3f& p : skinned.cpu_positions(m)) out += fmt::format("v {} {} {}\n", p.x(), p.y(), p.z());
    for (const Eigen::Vector3f& n : skinned.cpu_normals(m)) out += fmt::format("vn {} {} {}\n", n.x(), n.y(), n.z());
    for (const auto& t : skinned.meshes()[m].triangles)
      out += fmt::format("f {0}//{0} {1}//{1} {2}//{2}\n", t[0] + base, t[1] + base, t[2] + base);
    base += skinned.cpu_positions(m).size();
  }
  return out;
}

template <class T>
void append_binary(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// Binary little-endian PLY: all meshes as one, positions and normals per vertex.
std::string ply_bytes(const AnimatedCharacter& skinned) {
  std::size_t faces = 0;
  for (const SkinnedMesh& mesh : skinned.meshes()) faces += mesh.triangles.size();
  std::string out = fmt::format(
      "ply\nformat binary_little_endian 1.0\ncomment marionette skin {}\nelement vertex {}\nproperty float x\n"
      "property float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
      "element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
      skinned.character().source, skinned.vertex_count(), faces);
  for (std::size_t m = 0; m < skinned.meshes().size(); ++m)
    for (std::size_t v = 0; v < skinned.cpu_positions(m).size(); ++v) {
      out.append(reinterpret_cast<const char*>(skinned.cpu_positions(m)[v].data()), 3 * sizeof(float));
      out.append(reinterpret_cast<const char*>(skinned.cpu_normals(m)[v].data()), 3 * sizeof(float));
    }
  std::uint32_t base = 0;
  for (std::size_t m = 0; m < skinned.meshes().size(); ++m) {
    for (const auto& t : skinned.meshes()[m].triangles) {
      append_binary<std::uint8_t>(out, 3);
      for (std::uint32_t i : t) append_binary<std::uint32_t>(out, base + i);
    }
    base += static_cast<std::uint32_t>(skinned.cpu_positions(m).size());
  }
  return out;
}

void run_skin(const SkinOptions& o) {
  const std::filesystem::path out(o.out);
  require_extension("--out", o.out, {".obj", ".ply", ".f32"});
  const std::string ext = out.extension().string();
  if (o.time.has_value() == o.frame.has_value()) throw UsageError("skin: give either --time or --frame");
  const double when = o.time ? *o.time : *o.frame;
  if (!std::isfinite(when) || when < 0.0)
    throw UsageError(fmt::format("skin: expected a time or frame of at least 0, found {}", when));

  AnimatedCharacter skinned(load_for_command(o.spec, o.clip_file));
  const Character& c = skinned.character();
  if (c.meshes.empty()) throw UsageError(fmt::format("skin: {} has no skinned meshes", o.spec));
  // A character without clips keeps its rest pose.
  const std::optional<int> clip_index = select_clip(c, o.clip);
  const Clip* clip = clip_index ? &c.clips[static_cast<std::size_t>(*clip_index)] : nullptr;
  const double time = clip ? clip_time(*clip, o) : 0.0;
  skinned.update({clip_index.value_or(0), time, WrapMode::Clamp});
  skinned.skin_on_cpu(o.method == "dqs" ? SkinningMethod::DualQuaternion : SkinningMethod::Linear);
  write_file_atomically(out, ext == ".f32"   ? f32_bytes(skinned)
                             : ext == ".obj" ? obj_text(skinned)
                                             : ply_bytes(skinned));

  nlohmann::ordered_json summary;
  summary["source"] = c.source;
  summary["clip"] = clip ? nlohmann::ordered_json(clip->name()) : nlohmann::ordered_json();
  summary["time"] = time;
  summary["method"] = o.method;
  summary["out"] = o.out;
  nlohmann::ordered_json primitives = nlohmann::ordered_json::array();
  for (const SkinnedMesh& mesh : c.meshes)
    primitives.push_back(
        {{"name", mesh.name}, {"vertices", mesh.vertex_count()}, {"triangles", mesh.triangles.size()}});
  summary["primitives"] = std::move(primitives);
  summary["vertices"] = skinned.vertex_count();
  print_json(summary);
}

}  // namespace

void add_skin_command(CLI::App& app) {
  auto o = std::make_shared<SkinOptions>();
  auto* cmd = app.add_subcommand(
      "skin", "Pose every skinned mesh at one time and write the world-space vertices (OBJ, PLY or float32)");
  cmd->add_option("FILE", o->spec, "a character with skinned meshes (.gltf, .glb, ...)")->required();
  add_clip_option(*cmd, o->clip);  // a character without clips keeps its rest pose
  add_clip_file_option(*cmd, o->clip_file);
  auto time = std::make_shared<double>(0.0), frame = std::make_shared<double>(0.0);
  auto* time_option = cmd->add_option("--time", *time, "seconds into the clip (clamped to its duration)");
  auto* frame_option =
      cmd->add_option("--frame", *frame, "frame F of a BVH clip; for keyframed clips (glTF, FBX) the time F / 30 s");
  time_option->excludes(frame_option);
  cmd->add_option("--method", o->method, "lbs (linear blend, default) or dqs (dual quaternions)")
      ->check(CLI::IsMember({"lbs", "dqs"}));
  cmd->add_option("--out", o->out,
                  "output: .obj, .ply (binary) or .f32 (each mesh's vertices as little-endian float32 x y z, "
                  "meshes in file order), written atomically")
      ->required();
  cmd->callback([=] {
    if (time_option->count() > 0) o->time = *time;
    if (frame_option->count() > 0) o->frame = *frame;
    run_skin(*o);
  });
}

}  // namespace marionette::cli
