#include <csignal>
#include <cstdio>
#include <exception>
#include <new>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/output_error.hpp"
#include "marionette/project/clip_file.hpp"

namespace marionette::cli {

Character load_for_command(std::string_view spec, const std::string& clip_file) {
  Character c = open_document(spec).character;
  if (!clip_file.empty()) {
    c.clips.clear();
    load_clip_onto(c, clip_file);
  }
  for (const std::string& w : c.warnings) fmt::print(stderr, "{}\n", w);
  return c;
}

void add_clip_file_option(CLI::App& command, std::string& clip_file) {
  command.add_option("--clip-file", clip_file,
                     "play the clips of this file instead, matched to FILE's joints by name (walk.fbx on arnaud.fbx)");
}

void print_json(const nlohmann::ordered_json& result, int indent) {
  fmt::print("{}\n", result.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace));
}

}  // namespace marionette::cli

int main(int argc, char** argv) {
  using namespace marionette;
  // A write past RLIMIT_FSIZE then fails with EFBIG, which write_file_atomically reports (removing its
  // temporary file), instead of the signal killing the program mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"Marionette: skeletal character animation. FILE is a .bvh, .gltf or .glb file or \"builtin:\"."};
  app.require_subcommand(0, 1);
  cli::add_info_command(app);
  cli::add_pose_command(app);
  cli::add_convert_command(app);
  cli::add_bench_command(app);
  cli::add_skin_command(app);
  cli::add_view_command(app);
  cli::add_render_command(app);
  cli::add_bench_render_command(app);
  cli::add_bake_command(app);
  cli::add_ik_command(app);
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) cli::run_default_view();
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const InputError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 1;
  } catch (const OutputError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 4;
  } catch (const std::bad_alloc&) {
    // Readers bound what they allocate by what a file holds or by documented limits; this is the last line
    // behind them, and still the input's doing.
    fmt::print(stderr, "marionette: out of memory: the input needs more memory than this process may use\n");
    return 1;
  } catch (const cli::UsageError& e) {
    fmt::print(stderr, "marionette: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "marionette: internal error: {}\n", e.what());
    return 3;
  }
  return 0;
}
