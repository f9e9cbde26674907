#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/gltf/gltf_writer.hpp"

namespace marionette::cli {
namespace {

struct ConvertOptions {
  std::string in;
  std::string out;
  std::string clip;
  std::string clip_file;
};

void run_convert(const ConvertOptions& o) {
  require_extension("OUT", o.out, {".bvh", ".glb"});
  const std::filesystem::path out(o.out);
  const Character c = load_for_command(o.in, o.clip_file);
  if (out.extension() == ".glb") return write_glb(out, c.skeleton, c.meshes, c.clips);
  // No clip: no frames, on the character's own channels, or on none (glTF, FBX, COLLADA).
  ChannelClip empty;
  empty.layout = c.channel_layout.value_or(
      ChannelLayout(std::vector<std::vector<Channel>>(static_cast<std::size_t>(c.skeleton.joint_count()))));
  const std::optional<int> clip = select_clip(c, o.clip);
  const ChannelClip* motion = clip ? c.clips[static_cast<std::size_t>(*clip)].channels() : &empty;
  if (motion == nullptr)
    throw UsageError(fmt::format("convert: clip \"{}\" of {} is keyframed; BVH output takes channel motion",
                                 c.clips[static_cast<std::size_t>(*clip)].name(), o.in));
  std::vector<std::string> warnings;
  write_bvh(out, c.skeleton, *motion, &warnings);
  for (const std::string& w : warnings) fmt::print(stderr, "{}: {}\n", o.out, w);
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto o = std::make_shared<ConvertOptions>();
  auto* cmd =
      app.add_subcommand("convert", "Convert a character: IN (any file it reads, or builtin:) to OUT (.bvh or .glb)");
  cmd->add_option("IN", o->in, "input file or builtin:")->required();
  cmd->add_option("OUT", o->out,
                  "output file, written atomically: .bvh (skeleton and one channel clip) or .glb (skeleton, "
                  "skinned meshes and every clip)")
      ->required();
  add_clip_option(*cmd, o->clip);  // for .bvh output
  add_clip_file_option(*cmd, o->clip_file);
  cmd->callback([o] { run_convert(*o); });
}

}  // namespace marionette::cli
