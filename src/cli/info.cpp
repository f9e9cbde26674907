#include <algorithm>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/animation/clip.hpp"
#include "marionette/io/humanoid_map_file.hpp"
#include "marionette/platform/simd_target.hpp"
#include "marionette/retarget/humanoid_map.hpp"
#include "marionette/skeleton/local_to_model.hpp"
#include "marionette/skeleton/normalization.hpp"

namespace marionette::cli {
namespace {

Eigen::AlignedBox3d posed_bounds(const Skeleton& s, const Pose& pose) {
  std::vector<Transform> model(s.joint_count());
  LocalToModelJob{&s, &pose, Transform::Identity(), model}.run();
  return skeleton_bounds(s, model);
}

nlohmann::ordered_json box_json(const Eigen::AlignedBox3d& b) {
  return {{"min", {b.min().x(), b.min().y(), b.min().z()}}, {"max", {b.max().x(), b.max().y(), b.max().z()}}};
}

// The joint's BVH channels ("" without a layout: glTF, FBX, COLLADA).
std::string channel_list(const ChannelLayout* layout, int joint) {
  std::vector<std::string_view> names;
  if (layout != nullptr)
    for (Channel c : layout->channels(joint)) names.push_back(channel_name(c));
  return fmt::format("{}", fmt::join(names, " "));
}

std::string order_name(const ChannelLayout* layout, int joint) {
  if (layout == nullptr) return "none";
  if (auto order = layout->euler_order(joint)) return order->name();
  std::string axes;
  for (Axis a : layout->rotation_axes(joint)) axes += static_cast<char>('X' + static_cast<int>(a));
  return axes.empty() ? "none" : axes;
}

// Vertices by how many joints weigh them (non-zero weights).
std::map<int, std::size_t> influence_histogram(const std::vector<SkinnedMesh>& meshes) {
  std::map<int, std::size_t> histogram;
  for (const SkinnedMesh& m : meshes)
    for (std::size_t v = 0; v < m.vertex_count(); ++v) {
      const auto w = m.vertex_weights(v);
      ++histogram[static_cast<int>(std::count_if(w.begin(), w.end(), [](float x) { return x > 0.0f; }))];
    }
  return histogram;
}

// Meshes with the same inverse bind matrices share a skin.
std::size_t skin_count(const std::vector<SkinnedMesh>& meshes) {
  const auto same = [](const std::vector<Transform>& a, const std::vector<Transform>& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                      [](const Transform& x, const Transform& y) { return x.matrix() == y.matrix(); });
  };
  std::vector<const std::vector<Transform>*> skins;
  for (const SkinnedMesh& m : meshes)
    if (std::none_of(skins.begin(), skins.end(), [&](const auto* s) { return same(*s, m.inverse_bind); }))
      skins.push_back(&m.inverse_bind);
  return skins.size();
}

void run_info(const std::string& spec, const std::string& clip_file, bool json) {
  const Character c = load_for_command(spec, clip_file);
  const Skeleton& s = c.skeleton;
  const Eigen::AlignedBox3d rest = posed_bounds(s, rest_pose(s));

  nlohmann::ordered_json out;
  out["source"] = c.source;
  std::vector<std::string> roots;
  for (int r : s.roots()) roots.push_back(s.joint(r).name);
  out["roots"] = roots;
  out["joints"] = s.joint_count();
  out["end_sites"] = s.end_sites().size();
  const ChannelLayout* layout = c.layout();
  const int channel_count = layout != nullptr ? layout->channel_count() : 0;
  out["channels"] = channel_count;
  std::map<std::string, int> orders;
  nlohmann::ordered_json joints = nlohmann::ordered_json::array();
  for (int j = 0; j < s.joint_count(); ++j) {
    const Joint& joint = s.joint(j);
    ++orders[order_name(layout, j)];
    joints.push_back(
        {{"name", joint.name},
         {"parent", joint.parent < 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(s.joint(joint.parent).name)},
         {"channels", channel_list(layout, j)},
         {"order", order_name(layout, j)}});
  }
  out["euler_orders"] = orders;
  out["height"] = rest.isEmpty() ? 0.0 : rest.sizes().y();
  if (c.unit_scale_factor) out["unit_scale_factor"] = *c.unit_scale_factor;
  out["rest_bounds"] = box_json(rest);
  std::size_t vertices = 0, triangles = 0;
  nlohmann::ordered_json meshes = nlohmann::ordered_json::array();
  for (const SkinnedMesh& m : c.meshes) {
    vertices += m.vertex_count();
    triangles += m.triangles.size();
    meshes.push_back({{"name", m.name},
                      {"vertices", m.vertex_count()},
                      {"triangles", m.triangles.size()},
                      {"influences_per_vertex", m.influences_per_vertex}});
    // The GPU skin program reads fewer: say what it draws with.
    if (m.influences_per_vertex > kGpuInfluences) meshes.back()["gpu_influences_per_vertex"] = kGpuInfluences;
  }
  out["meshes"] = c.meshes.size();
  out["vertices"] = vertices;
  out["triangles"] = triangles;
  out["skins"] = skin_count(c.meshes);
  const std::map<int, std::size_t> histogram = influence_histogram(c.meshes);
  nlohmann::ordered_json influences = nlohmann::ordered_json::object();
  for (const auto& [count, n] : histogram) influences[std::to_string(count)] = n;
  out["influences"] = std::move(influences);  // vertices by the number of joints that weigh them
  nlohmann::ordered_json clips = nlohmann::ordered_json::array();
  for (const Clip& clip : c.clips) {
    nlohmann::ordered_json j = {{"name", clip.name()}, {"duration", clip.duration()}};
    // Motion bounds over the frames, or over 60 samples a second of a keyframe clip.
    double step = 1.0 / 60.0;
    const ChannelClip* channels = clip.channels();
    if (channels) {
      j["frames"] = channels->frame_count;
      j["frame_time"] = channels->frame_time;
      j["fps"] = 1.0 / channels->frame_time;
      step = channels->frame_time;
    } else {
      j["keyframed"] = true;
    }
    const ClipPlayer player(s, clip);
    Pose pose(s.joint_count());
    Eigen::AlignedBox3d motion;
    // A channel clip by frame index: a loop on time would not end for a frame time of 1e-300.
    const auto more = [&](int i) { return channels ? i < channels->frame_count : i * step <= clip.duration() + 1e-9; };
    for (int i = 0; more(i); ++i) {
      player.sample(i * step, WrapMode::Clamp, pose);
      motion.extend(posed_bounds(s, pose));
    }
    j["motion_bounds"] = box_json(motion);
    clips.push_back(std::move(j));
  }
  out["clips"] = clips;
  out["joint_list"] = joints;
  out["mesh_list"] = std::move(meshes);

  if (json) {
    print_json(out, 2);
    return;
  }
  fmt::print("source:     {}\n", c.source);
  fmt::print("roots:      {}\n", fmt::join(roots, ", "));
  fmt::print("joints:     {} ({} end sites, {} channels)\n", s.joint_count(), s.end_sites().size(), channel_count);
  std::vector<std::string> order_counts;
  for (const auto& [name, count] : orders) order_counts.push_back(fmt::format("{} x{}", name, count));
  fmt::print("orders:     {}\n", fmt::join(order_counts, ", "));
  fmt::print("height:     {:.6g} (rest pose, file units)\n", out["height"].get<double>());
  if (c.unit_scale_factor) fmt::print("units:      {:.6g} cm per unit (FBX UnitScaleFactor)\n", *c.unit_scale_factor);
  if (!rest.isEmpty())
    fmt::print("bounds:     ({:.6g}, {:.6g}, {:.6g}) to ({:.6g}, {:.6g}, {:.6g})\n", rest.min().x(), rest.min().y(),
               rest.min().z(), rest.max().x(), rest.max().y(), rest.max().z());
  if (!c.meshes.empty()) {
    fmt::print("meshes:     {} ({} vertices, {} triangles, {} skin{})\n", c.meshes.size(), vertices, triangles,
               out["skins"].get<std::size_t>(), out["skins"].get<std::size_t>() == 1 ? "" : "s");
    std::vector<std::string> counts;
    for (const auto& [count, n] : histogram) counts.push_back(fmt::format("{} x{}", count, n));
    fmt::print("influences: {} (vertices by joints weighing them)\n", fmt::join(counts, ", "));
  }
  for (const Clip& clip : c.clips) {
    if (const ChannelClip* channels = clip.channels())
      fmt::print("clip:       \"{}\": {} frames at {:.6g} fps, {:.6g} s\n", clip.name(), channels->frame_count,
                 1.0 / channels->frame_time, clip.duration());
    else
      fmt::print("clip:       \"{}\": keyframed, {:.6g} s\n", clip.name(), clip.duration());
  }
  fmt::print("joint list:\n");
  for (int j = 0; j < s.joint_count(); ++j) {
    const Joint& joint = s.joint(j);
    fmt::print("  {:<28} parent {:<24} {} [{}]\n", joint.name, joint.parent < 0 ? "-" : s.joint(joint.parent).name,
               order_name(layout, j), channel_list(layout, j));
  }
  if (!c.meshes.empty()) fmt::print("mesh list:\n");
  for (const SkinnedMesh& m : c.meshes)
    fmt::print("  {:<28} {} vertices, {} triangles, {} influence{} per vertex{}\n", m.name, m.vertex_count(),
               m.triangles.size(), m.influences_per_vertex, m.influences_per_vertex == 1 ? "" : "s",
               m.influences_per_vertex > kGpuInfluences
                   ? fmt::format(" (the GPU path draws the {} heaviest)", kGpuInfluences)
                   : "");
}

// The humanoid map found on the character's rest pose: the map file's JSON with the roles left empty and the
// detection's notes, or the same as text.
void run_humanoid_info(const std::string& spec, const std::string& clip_file, bool json) {
  const Character c = load_for_command(spec, clip_file);
  const HumanoidDetection found =
      find_humanoid_reference(c.skeleton, c.clips.empty() ? nullptr : &c.clips.front(), std::nullopt).detection;
  std::vector<std::string> unfilled, missing_core;
  for (int r = 0; r < kHumanoidRoleCount; ++r)
    if (found.map.roles[r].empty()) unfilled.emplace_back(humanoid_role_name(static_cast<HumanoidRole>(r)));
  for (HumanoidRole role : found.map.missing_core_roles()) missing_core.emplace_back(humanoid_role_name(role));
  if (json) {
    nlohmann::ordered_json out = nlohmann::ordered_json::parse(format_humanoid_map(c.skeleton, found.map));
    out["unfilled"] = unfilled;
    out["missing_core"] = missing_core;
    out["notes"] = found.notes;
    return print_json(out, 2);
  }
  fmt::print("source:     {}\n", c.source);
  for (int r = 0; r < kHumanoidRoleCount; ++r) {
    if (found.map.roles[r].empty()) continue;
    std::vector<std::string_view> names;
    for (int j : found.map.roles[r]) names.push_back(c.skeleton.joint(j).name);
    fmt::print("  {:<16} {}\n", humanoid_role_name(static_cast<HumanoidRole>(r)), fmt::join(names, ", "));
  }
  fmt::print("unfilled:   {}\n", unfilled.empty() ? "none" : fmt::format("{}", fmt::join(unfilled, ", ")));
  fmt::print("humanoid:   {}\n", missing_core.empty() ? "yes (every core role filled)"
                                                      : fmt::format("no, missing {}", fmt::join(missing_core, ", ")));
  for (const std::string& note : found.notes) fmt::print("note:       {}\n", note);
}

// The machine the SIMD code runs on: the CPU, the target in force (MARIONETTE_SIMD), the hardware threads.
void run_system_info(bool json) {
  if (const std::optional<std::string> error = simd_environment_error()) throw UsageError(*error);
  const nlohmann::ordered_json out = {{"cpu", cpu_model()},
                                      {"simd_target", simd_target_name(simd_target())},
                                      {"threads", std::thread::hardware_concurrency()}};
  if (json) return print_json(out, 2);
  fmt::print("cpu:         {}\nsimd target: {}\nthreads:     {}\n", out["cpu"].get<std::string>(),
             out["simd_target"].get<std::string>(), out["threads"].get<unsigned>());
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "Describe a character: joints, channels, orders, meshes, clips, bounds");
  auto spec = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto clip_file = std::make_shared<std::string>();
  auto system = std::make_shared<bool>(false);
  auto humanoid = std::make_shared<bool>(false);
  auto* file = cmd->add_option("FILE", *spec, "a character file (.bvh, .gltf, .glb, ...) or builtin:");
  add_clip_file_option(*cmd, *clip_file);
  cmd->add_flag("--json", *json, "print JSON");
  cmd->add_flag("--system", *system, "describe this machine instead: CPU, SIMD target in force, threads")
      ->excludes(file);
  cmd->add_flag("--humanoid", *humanoid,
                "print the humanoid map found on the rest pose (the --map file of retarget) and the roles left empty");
  cmd->callback([spec, clip_file, json, system, humanoid] {
    if (*system) return run_system_info(*json);
    if (spec->empty()) throw UsageError("info: FILE is required (or --system)");
    if (*humanoid) return run_humanoid_info(*spec, *clip_file, *json);
    run_info(*spec, *clip_file, *json);
  });
}

}  // namespace marionette::cli
