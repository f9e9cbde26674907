#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>

#include <fmt/format.h>

#include "commands.hpp"
#include "marionette/io/errors.hpp"

int main(int argc, char** argv) {
  using namespace marionette;
  // A write past RLIMIT_FSIZE then fails with EFBIG, which write_file_atomically reports (removing its
  // temporary file) as an OutputError, instead of the signal killing the program mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "Marionette: skeletal character animation. FILE is a .bvh file (with NAME.bvhobj, NAME.weights and "
      "NAME.names beside it, its skinned mesh), a .gltf or .glb file, an .fbx or .dae file, an animation project "
      "(.json) or \"builtin:\", the built-in character. DB is a motion-matching database (.mmdb) from `match build`.\n"
      "Exit codes: 0 done, 1 bad input, 2 bad usage, 3 internal error (out of memory, or a bug: please report "
      "it), 4 a failed write."};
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
  cli::add_retarget_command(app);
  cli::add_match_command(app);
  cli::add_prior_command(app);
  cli::add_capture_command(app);
  cli::add_bench_capture_command(app);
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) cli::run_default_view();
    // Results are buffered: a stdout that cannot take them (a full disk) fails here, not silently at exit.
    if (std::fflush(stdout) != 0) throw OutputError(fmt::format("stdout: cannot write: {}", std::strerror(errno)));
  } catch (const CLI::ParseError& e) {
    // --help and --version are ParseErrors that exit 0.
    return app.exit(e) == 0 ? exit_code::kDone : exit_code::kBadUsage;
  } catch (const InputError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return exit_code::kBadInput;
  } catch (const cli::UsageError& e) {
    fmt::print(stderr, "marionette: {}\n", e.what());
    return exit_code::kBadUsage;
  } catch (const OutputError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return exit_code::kOutputFailed;
  } catch (const std::exception& e) {
    fmt::print(stderr, "marionette: internal error (out of memory, or a bug: please report it): {}\n", e.what());
    return exit_code::kInternalError;
  }
  return exit_code::kDone;
}
