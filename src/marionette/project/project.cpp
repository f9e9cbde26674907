#include "marionette/project/project.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "marionette/animation/limits.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/json_input.hpp"
#include "marionette/math/transform.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// JSON text of a string, quoted and escaped; bytes that are not UTF-8 (BVH joint names may hold any) become
// U+FFFD rather than an exception.
std::string json_string(std::string_view s) {
  return json(std::string(s)).dump(-1, ' ', false, json::error_handler_t::replace);
}

// The joint a project names. Joint names are saved through escape_bytes, exact for any bytes; a name that does
// not unescape (hand-written) is taken as it is. Files from before the escape saved U+FFFD for stray bytes, so
// a name also matches the one joint whose name reads the same after that replacement.
std::optional<int> find_joint(const Skeleton& skeleton, const std::string& name) {
  if (const std::optional<std::string> bytes = unescape_bytes(name))
    if (const std::optional<int> j = skeleton.find(*bytes)) return j;
  if (const std::optional<int> j = skeleton.find(name)) return j;
  const std::string saved = json_string(name);
  std::optional<int> found;
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    if (json_string(skeleton.joint(j).name) != saved) continue;
    if (found) return std::nullopt;  // two joints read the same: neither is meant more than the other
    found = j;
  }
  return found;
}

PoseKey read_key(const JsonReader& r, const json& value, const std::string& path, const Character& character,
                 const std::string& character_spec) {
  if (!value.is_object()) r.fail(path, "a key object", describe_json(value));
  const Skeleton& skeleton = character.skeleton;
  PoseKey key;
  key.time = r.number(r.field(value, path, "time"), path + ".time");
  if (key.time < 0.0 || key.time > kMaxKeyTime)
    r.fail(path + ".time", fmt::format("a time in [0, {}] seconds", kMaxKeyTime), describe_json(value["time"]));
  if (const auto it = value.find("interpolation"); it != value.end()) {
    const std::optional<KeyInterpolation> i = parse_key_interpolation(r.string(*it, path + ".interpolation"));
    if (!i) r.fail(path + ".interpolation", "\"step\", \"linear\" or \"spline\"", describe_json(*it));
    key.interpolation = *i;
  }
  key.ease_in = r.boolean(value, path, "ease_in", false);
  key.ease_out = r.boolean(value, path, "ease_out", false);
  key.pose = rest_pose(skeleton);
  key.pose.scales.clear();
  const auto joints = value.find("joints");
  if (joints == value.end()) return key;
  if (!joints->is_object()) r.fail(path + ".joints", "an object of joints by name", describe_json(*joints));
  for (const auto& [name, joint_value] : joints->items()) {
    const std::string joint_path = fmt::format("{}.joints.{}", path, name);
    const std::optional<int> j = find_joint(skeleton, name);
    if (!j) r.fail(joint_path, fmt::format("a joint of {}", character_spec), fmt::format("\"{}\"", name));
    if (!joint_value.is_object())
      r.fail(joint_path, "an object with \"rotation\" or \"euler\"", describe_json(joint_value));
    const auto rotation = joint_value.find("rotation"), euler = joint_value.find("euler");
    if (rotation != joint_value.end() && euler != joint_value.end())
      r.fail(joint_path, "\"rotation\" or \"euler\", not both", "both");
    if (rotation != joint_value.end()) {
      const Eigen::Vector4d xyzw = r.numbers<4>(*rotation, joint_path + ".rotation");
      // stableNorm: components near 1e308 would overflow norm() and give NaN.
      const double norm = xyzw.stableNorm();
      if (!(norm >= 1e-6 && std::isfinite(norm)))
        r.fail(joint_path + ".rotation", "a unit quaternion x y z w", describe_json(*rotation));
      // Eigen's coefficients are x y z w too. A unit quaternion is kept bit for bit, so that saving and loading
      // gives the same keys.
      key.pose.rotations[*j] = Eigen::Quaterniond(std::abs(norm - 1.0) < 1e-12 ? xyzw : Eigen::Vector4d(xyzw / norm));
    } else if (euler != joint_value.end()) {
      const Eigen::Vector3d degrees = r.numbers<3>(*euler, joint_path + ".euler");
      key.pose.rotations[*j] = euler_to_quaternion(degrees * kDegreesToRadians, editing_order(character.layout(), *j));
    }
    if (const auto t = joint_value.find("translation"); t != joint_value.end()) {
      const Eigen::Vector3d translation = r.numbers<3>(*t, joint_path + ".translation");
      // Posing adds translations along chains and squares them for lengths: 1e308 would end in inf and NaN.
      if (translation.cwiseAbs().maxCoeff() > kMaxProjectTranslation)
        r.fail(joint_path + ".translation", fmt::format("a translation within {:g} units", kMaxProjectTranslation),
               describe_json(*t));
      key.pose.translations[*j] = translation;
    }
  }
  return key;
}

}  // namespace

std::string resolve_character_spec(const fs::path& project_path, std::string_view spec) {
  if (spec == kBuiltinSpec) return std::string(spec);
  const fs::path character(spec);
  if (character.is_absolute()) return character.string();
  return (project_path.parent_path() / character).lexically_normal().string();
}

Project parse_project(std::string_view text, const fs::path& path) {
  const std::string file = path.string();
  const json doc = parse_json_text(text, file);
  const JsonReader r(file);
  if (!doc.is_object()) r.fail("(top)", "a project object", describe_json(doc));
  const json& format = r.field(doc, "(top)", "format");
  if (!format.is_string() || format.get<std::string>() != kProjectFormat)
    r.fail("format", fmt::format("\"{}\"", kProjectFormat), describe_json(format));
  const json& version = r.field(doc, "(top)", "version");
  if (!version.is_number_integer() || version.get<long long>() < 1)
    r.fail("version", "a version number", describe_json(version));
  if (version.get<long long>() > kProjectVersion)
    throw InputError(fmt::format("{}: made by a newer Marionette (version {}), this one reads version {}", file,
                                 version.get<long long>(), kProjectVersion));
  Project project;
  const json& character = r.field(doc, "(top)", "character");
  project.character_spec = r.string(character, "character");
  constexpr std::string_view kCharacter = "a character file (.bvh, .gltf, .glb, .fbx, .dae) or \"builtin:\"";
  // An empty path would name the project's folder, and a NUL would cut the path short.
  if (project.character_spec.empty() || project.character_spec.find('\0') != std::string::npos)
    r.fail("character", kCharacter, describe_json(character));
  const std::string spec = resolve_character_spec(path, project.character_spec);
  // A project is no character (it would load projects without end): neither this one, under any spelling
  // of its name, nor another.
  std::error_code error;
  if (spec != kBuiltinSpec && fs::equivalent(spec, path, error))
    r.fail("character", kCharacter, fmt::format("the project itself, \"{}\"", project.character_spec));
  if (!is_character_spec(spec)) r.fail("character", kCharacter, fmt::format("\"{}\"", project.character_spec));
  project.character = load_character(spec);
  RawPoseKeys& clip = project.clip;
  clip.name = path.stem().string();
  if (const auto it = doc.find("name"); it != doc.end()) clip.name = r.string(*it, "name");
  clip.length = r.number(r.field(doc, "(top)", "length"), "length");
  if (clip.length < 0.0 || clip.length > kMaxKeyTime)
    r.fail("length", fmt::format("a length in [0, {}] seconds", kMaxKeyTime), describe_json(doc["length"]));
  if (const auto it = doc.find("fps"); it != doc.end()) {
    clip.fps = r.number(*it, "fps");
    if (clip.fps <= 0.0 || clip.fps > kMaxFps)
      r.fail("fps", fmt::format("a frame rate in (0, {}]", kMaxFps), describe_json(*it));
  }
  clip.loop = r.boolean(doc, "(top)", "loop", false);
  const json& keys = r.field(doc, "(top)", "keys");
  if (!keys.is_array()) r.fail("keys", "an array of keys", describe_json(keys));
  // Every key holds a whole pose: the limits bound what they take before any is made.
  if (keys.size() > kMaxProjectKeys)
    r.fail("keys", fmt::format("at most {} keys", kMaxProjectKeys), describe_json(keys));
  const auto joint_count = static_cast<std::size_t>(project.character.skeleton.joint_count());
  if (keys.size() * joint_count > kMaxProjectJointPoses)
    r.fail("keys",
           fmt::format("at most {} joint poses (keys times joints; {} keys for {} joints)", kMaxProjectJointPoses,
                       kMaxProjectJointPoses / std::max<std::size_t>(joint_count, 1), joint_count),
           describe_json(keys));
  clip.keys.reserve(keys.size());
  for (std::size_t k = 0; k < keys.size(); ++k)
    clip.keys.push_back(read_key(r, keys[k], fmt::format("keys[{}]", k), project.character, project.character_spec));
  sort_keys(clip);
  if (const std::string problem = validate_pose_keys(clip, project.character.skeleton.joint_count()); !problem.empty())
    throw InputError(fmt::format("{}: {}", file, problem));
  return project;
}

Project read_project(const fs::path& path) { return parse_project(read_file(path), path); }

std::string format_project(const fs::path& path, std::string_view character_spec, const Skeleton& skeleton,
                           const RawPoseKeys& clip) {
  if (const std::string problem = validate_pose_keys(clip, skeleton.joint_count()); !problem.empty())
    throw std::invalid_argument("format_project: " + problem);
  std::string spec(character_spec);
  if (spec != kBuiltinSpec) {
    // Relative to the project's folder, so that the two can move together.
    const fs::path folder = fs::absolute(path).parent_path();
    spec = fs::absolute(fs::path(spec)).lexically_normal().lexically_relative(folder).generic_string();
  }
  std::string out = fmt::format(
      "{{\n  \"format\": {},\n  \"version\": {},\n  \"character\": {},\n  \"name\": {},\n  \"length\": {},\n"
      "  \"fps\": {},\n  \"loop\": {},\n  \"keys\": [",
      json_string(kProjectFormat), kProjectVersion, json_string(spec), json_string(clip.name), clip.length, clip.fps,
      clip.loop);
  for (std::size_t k = 0; k < clip.keys.size(); ++k) {
    const PoseKey& key = clip.keys[k];
    out += fmt::format(
        "{}\n    {{\"time\": {}, \"interpolation\": \"{}\", \"ease_in\": {}, \"ease_out\": {}, \"joints\": {{",
        k == 0 ? "" : ",", key.time, key_interpolation_name(key.interpolation), key.ease_in, key.ease_out);
    for (int j = 0; j < skeleton.joint_count(); ++j) {
      const Eigen::Quaterniond& q = key.pose.rotations[j];
      const Eigen::Vector3d& t = key.pose.translations[j];
      out += fmt::format("{}\n      {}: {{\"rotation\": [{}, {}, {}, {}], \"translation\": [{}, {}, {}]}}",
                         j == 0 ? "" : ",", json_string(escape_bytes(skeleton.joint(j).name)), q.x(), q.y(), q.z(),
                         q.w(), t.x(), t.y(), t.z());
    }
    out += "}}";
  }
  out += clip.keys.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

void write_project(const fs::path& path, std::string_view character_spec, const Skeleton& skeleton,
                   const RawPoseKeys& clip) {
  write_file_atomically(path, format_project(path, character_spec, skeleton, clip));
}

}  // namespace marionette
