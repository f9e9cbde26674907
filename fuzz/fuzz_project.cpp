// parse_project on arbitrary bytes, against the built-in character (a relative character path resolves under a
// folder that does not exist). InputError is the expected way to fail; anything else (a crash, another
// exception, a sanitizer report, a stack overflow on deep nesting) is a bug. What parses must be consistent:
// its keys validate against the character's skeleton.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "marionette/io/input_error.hpp"
#include "marionette/project/project.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace marionette;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const Project project = parse_project(text, "/nonexistent/marionette-fuzz/fuzz.json");
    const std::string problem = validate_keyed_clip(project.clip, project.character.skeleton.joint_count());
    if (!problem.empty()) {
      std::fprintf(stderr, "fuzz_project: a parsed project does not validate: %s\n", problem.c_str());
      std::abort();
    }
  } catch (const InputError&) {
  }
  return 0;
}
