// The three course-format parsers (NAME.bvhobj, NAME.names, NAME.weights) on arbitrary bytes: the input is
// cut at its first two 0xff bytes into OBJ text, names and weights, read against a small fixed skeleton.
// InputError is the expected way to fail; anything else is a bug. What parses must be consistent: triangle
// indices inside the vertices, one weight list per vertex with joints of the skeleton.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "marionette/course/course_reader.hpp"
#include "marionette/io/input_error.hpp"

#include "fuzz_bug.hpp"

namespace {

using namespace marionette;

Skeleton arm() {
  Skeleton s;
  s.add_joint({.name = "Shoulder", .parent = -1});
  s.add_joint({.name = "Elbow", .parent = 0, .offset = {0, 1, 0}});
  s.add_joint({.name = "Wrist", .parent = 1, .offset = {0, 1, 0}});
  return s;
}

// The next part of `rest`, up to a 0xff byte or the end.
std::string_view next_part(std::string_view& rest) {
  const std::size_t cut = rest.find('\xff');
  const std::string_view part = rest.substr(0, cut);
  rest = cut == std::string_view::npos ? std::string_view() : rest.substr(cut + 1);
  return part;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Skeleton skeleton = arm();
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  const std::string_view obj_text = next_part(rest), names_text = next_part(rest), weights_text = rest;
  try {
    const CourseObj obj = parse_course_obj(obj_text, "fuzz.bvhobj");
    for (const auto& t : obj.triangles)
      for (const std::uint32_t v : t)
        if (v >= obj.positions.size()) fuzz_bug("a triangle index past the vertices");
    const std::vector<int> joints = parse_course_names(names_text, "fuzz.names", skeleton, "fuzz.bvh");
    for (const int j : joints)
      if (j < 0 || j >= skeleton.joint_count()) fuzz_bug("a name outside the skeleton");
    const std::vector<std::vector<Influence>> weights =
        parse_course_weights(weights_text, "fuzz.weights", joints, obj.positions.size(), "fuzz.bvhobj");
    if (weights.size() != obj.positions.size()) fuzz_bug("not one weight list per vertex");
    for (const auto& list : weights)
      for (const Influence& i : list)
        if (i.joint < 0 || i.joint >= skeleton.joint_count()) fuzz_bug("a weight for a joint outside the skeleton");
  } catch (const InputError&) {
  }
  return 0;
}
