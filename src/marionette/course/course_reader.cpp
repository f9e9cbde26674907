#include "marionette/course/course_reader.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "marionette/io/file.hpp"
#include "marionette/io/imported_mesh.hpp"
#include "marionette/io/text_cursor.hpp"
#include "marionette/skeleton/bind_pose.hpp"

namespace marionette {
namespace {

// The three formats are line based: a statement's tokens must be on its line, so the cursor's own
// skip_whitespace (which crosses line ends) is only used between statements.
bool more_on_line(TextCursor& in) {
  in.skip_blanks();
  return !in.at_line_end();
}

[[noreturn]] void fail_here(TextCursor& in, std::string_view expected) {
  in.fail(in.location(), expected, in.describe_next());
}

// A number on this line that fits a float (the mesh's precision) and is at least `min`.
float float_on_line(TextCursor& in, std::string_view what, double min) {
  if (!more_on_line(in)) fail_here(in, what);
  const TextLocation at = in.location();
  const std::string_view token = in.peek_word();
  const double value = in.number(what);
  // Compared before the cast: converting a double past float's range is undefined behaviour.
  if (std::abs(value) > std::numeric_limits<float>::max() || value < min) in.fail(at, what, TextCursor::quote(token));
  return static_cast<float>(value);
}

// An OBJ vertex reference "a", "a/b", "a//c" or "a/b/c": a counted from 1, or back from the last vertex so far
// when negative.
std::uint32_t vertex_index(const TextCursor& in, TextLocation at, std::string_view token, std::size_t count) {
  const std::string_view digits = token.substr(0, token.find('/'));
  long long value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  const long long index = value < 0 ? static_cast<long long>(count) + value : value - 1;
  if (ec != std::errc() || end != digits.data() + digits.size() || value == 0 || index < 0 ||
      index >= static_cast<long long>(count))
    in.fail(at, count == 0 ? "a \"v\" line before the first face" : fmt::format("a vertex index from 1 to {}", count),
            TextCursor::quote(token));
  return static_cast<std::uint32_t>(index);
}

void read_face(TextCursor& in, CourseObj& obj) {
  std::vector<std::uint32_t> corners;
  while (more_on_line(in)) {
    const TextLocation at = in.location();
    corners.push_back(vertex_index(in, at, in.word(), obj.positions.size()));
  }
  if (corners.size() < 3) fail_here(in, "a vertex index (a face has at least 3)");
  for (std::size_t i = 1; i + 1 < corners.size(); ++i)
    obj.triangles.push_back({corners[0], corners[i], corners[i + 1]});
}

// "<k>.<digits>" (or a plain "<k>"): its integer part k, below `names`.
std::size_t joint_number(const TextCursor& in, TextLocation at, std::string_view token, std::size_t names) {
  std::size_t k = 0;
  const char* const last = token.data() + token.size();
  const auto [end, ec] = std::from_chars(token.data(), last, k);
  const std::string_view fraction(end, static_cast<std::size_t>(last - end));
  const bool digits_after_dot =
      fraction.empty() || (fraction[0] == '.' && std::all_of(fraction.begin() + 1, fraction.end(),
                                                             [](unsigned char c) { return std::isdigit(c); }));
  if (ec != std::errc() || !digits_after_dot || k >= names)
    in.fail(at, fmt::format("a joint number k.0 with k from 0 to {} (names counted from the last)", names - 1),
            TextCursor::quote(token));
  return k;
}

std::vector<Influence> read_vertex_weights(TextCursor& in, std::span<const int> name_joints) {
  const TextLocation line = in.location();
  // The count only bounds the loop: the list grows with the pairs actually read.
  const long long count = in.integer("a count of joint-weight pairs (1 to 65536)", 1, 1 << 16);
  std::vector<Influence> list;
  bool weighted = false;
  for (long long p = 0; p < count; ++p) {
    if (!more_on_line(in)) fail_here(in, fmt::format("joint-weight pair {} of {}", p + 1, count));
    const TextLocation at = in.location();
    const std::size_t k = joint_number(in, at, in.word(), name_joints.size());
    const float weight = float_on_line(in, "a weight (a finite number >= 0)", 0.0);
    list.push_back({name_joints[name_joints.size() - 1 - k], weight});
    weighted = weighted || weight > 0.0f;
  }
  if (more_on_line(in)) fail_here(in, fmt::format("end of line after {} joint-weight pairs", count));
  if (!weighted) in.fail(line, "a vertex with a weight above 0", "only zero weights");
  return list;
}

// The statements of the OBJ format (Wavefront's specification), which a mesh file may hold and this reader
// passes over: anything else means the file is no OBJ at all.
bool is_obj_keyword(std::string_view word) {
  static constexpr std::array<std::string_view, 38> kKeywords = {
      "vt",     "vn",     "vp",     "l",        "p",        "g",    "o",    "s",    "mg",         "usemtl",
      "mtllib", "usemap", "maplib", "cstype",   "deg",      "bmat", "step", "curv", "curv2",      "surf",
      "parm",   "trim",   "hole",   "scrv",     "sp",       "end",  "con",  "lod",  "shadow_obj", "trace_obj",
      "ctech",  "stech",  "bevel",  "c_interp", "d_interp", "call", "csh",  "res"};
  return word.starts_with('#') || std::find(kKeywords.begin(), kKeywords.end(), word) != kKeywords.end();
}

}  // namespace

CourseObj parse_course_obj(std::string_view text, std::string_view file) {
  TextCursor in(text, file);
  CourseObj obj;
  for (;;) {
    in.skip_whitespace();
    if (in.at_end()) return obj;
    const TextLocation at = in.location();
    const std::string_view keyword = in.word();
    if (keyword == "v") {
      Eigen::Vector3f p;
      for (int axis = 0; axis < 3; ++axis)
        p[axis] = float_on_line(in, "a coordinate (a number within float range)", std::numeric_limits<float>::lowest());
      obj.positions.push_back(p);
    } else if (keyword == "f") {
      read_face(in, obj);
    } else if (!is_obj_keyword(keyword)) {
      in.fail(at, "an OBJ statement (\"v\", \"f\", \"vn\", \"g\", \"#\", ...)", TextCursor::quote(keyword));
    }
    in.rest_of_line();  // the optional w of "v", and every other statement
  }
}

std::vector<int> parse_course_names(std::string_view text, std::string_view file, const Skeleton& skeleton,
                                    std::string_view skeleton_file) {
  TextCursor in(text, file);
  std::vector<int> joints;
  const std::string expected = fmt::format("a joint name of {}", skeleton_file);
  for (;;) {
    in.skip_whitespace();
    if (in.at_end()) break;
    const TextLocation at = in.location();
    const std::string_view name = in.rest_of_line();
    const std::optional<int> joint = skeleton.find(name);
    if (!joint) in.fail(at, expected, TextCursor::quote(name));
    joints.push_back(*joint);
  }
  if (joints.empty()) fail_here(in, expected);
  return joints;
}

std::vector<std::vector<Influence>> parse_course_weights(std::string_view text, std::string_view file,
                                                         std::span<const int> name_joints, std::size_t vertex_count,
                                                         std::string_view mesh_file) {
  TextCursor in(text, file);
  std::vector<std::vector<Influence>> influences;
  for (;;) {
    in.skip_whitespace();
    if (in.at_end()) break;
    if (influences.size() == vertex_count)
      fail_here(in, fmt::format("end of file after {} lines, one per vertex of {}", vertex_count, mesh_file));
    influences.push_back(read_vertex_weights(in, name_joints));
  }
  if (influences.size() < vertex_count)
    in.fail(in.location(), fmt::format("{} lines, one per vertex of {}", vertex_count, mesh_file),
            fmt::format("end of file after {}", influences.size()));
  return influences;
}

std::optional<CourseFiles> find_course_files(const std::filesystem::path& bvh, std::vector<std::string>& warnings) {
  const auto beside = [&](const char* extension) { return std::filesystem::path(bvh).replace_extension(extension); };
  const CourseFiles files{bvh, beside(".bvhobj"), beside(".names"), beside(".weights")};
  std::vector<std::string> present, missing;
  for (const std::filesystem::path* p : {&files.mesh, &files.names, &files.weights}) {
    std::error_code error;
    (std::filesystem::is_regular_file(*p, error) ? present : missing).push_back(p->filename().string());
  }
  if (missing.empty()) return files;
  if (!present.empty())
    warnings.push_back(fmt::format("{}: warning: {} lies beside it but {} does not; read as motion only", bvh.string(),
                                   present.front(), missing.front()));
  return std::nullopt;
}

SkinnedMesh read_course_mesh(const Skeleton& skeleton, const CourseFiles& files, std::vector<std::string>& warnings) {
  const std::string mesh_file = files.mesh.string();
  CourseObj obj = parse_course_obj(read_file(files.mesh), mesh_file);
  const std::vector<int> name_joints =
      parse_course_names(read_file(files.names), files.names.string(), skeleton, files.bvh.filename().string());
  const std::vector<std::vector<Influence>> influences =
      parse_course_weights(read_file(files.weights), files.weights.string(), name_joints, obj.positions.size(),
                           files.mesh.filename().string());
  SkinnedMesh mesh;
  mesh.name = files.bvh.stem().string();
  mesh.positions = std::move(obj.positions);
  mesh.triangles = std::move(obj.triangles);
  mesh.inverse_bind = rest_pose_inverse_binds(skeleton);
  finish_imported_mesh(mesh, influences, mesh_file, warnings);
  return mesh;
}

}  // namespace marionette
