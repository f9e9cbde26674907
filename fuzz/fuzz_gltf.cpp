// parse_gltf on arbitrary bytes, as JSON text and as GLB (the first byte picks). InputError is the expected
// way to fail; anything else (a crash, another exception, a sanitizer report) is a bug. What parses must
// be consistent: every mesh passes validation again, and every clip validates against the skeleton.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "marionette/gltf/gltf_reader.hpp"
#include "marionette/io/input_error.hpp"

#include "fuzz_bug.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace marionette;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  // External buffers resolve against a folder that does not exist, so a fuzzed URI reads nothing.
  const std::filesystem::path nowhere = "/nonexistent/marionette-fuzz";
  GltfFile file;
  try {
    file = parse_gltf(bytes, "fuzz.gltf", nowhere);
  } catch (const InputError&) {
    return 0;
  }
  const int joints = file.skeleton.joint_count();
  for (SkinnedMesh& mesh : file.meshes) {
    std::vector<std::string> warnings;
    if (const MeshProblem problem = validate_skinned_mesh(mesh, warnings))
      fuzz_bug("a parsed mesh does not validate:", *problem);
  }
  for (const RawTrackClip& clip : file.clips) {
    const std::string problem = validate_track_clip(clip, joints);
    if (!problem.empty()) fuzz_bug("a parsed clip does not validate:", problem);
  }
  return 0;
}
