#include "marionette/project/project.hpp"

#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "marionette/animation/pose_keys_animation.hpp"
#include "marionette/bvh/bvh.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/math/transform.hpp"
#include "marionette/project/document.hpp"
#include "support/program.hpp"
#include "support/shared_data.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using testing::TempDir;

RawPoseKeys some_keys(const Skeleton& s) {
  RawPoseKeys c;
  c.name = "test \"keys\"";
  c.length = 3.0;
  c.fps = 24.0;
  c.loop = true;
  for (int k = 0; k < 4; ++k) {
    PoseKey key;
    key.time = 0.7 * k + 0.1;
    key.pose = rest_pose(s);
    for (int j = 0; j < s.joint_count(); ++j)
      key.pose.rotations[j] = Quaterniond(Eigen::AngleAxisd(0.3 * k + 0.01 * j, Vector3d(1, k, j).normalized()));
    key.pose.translations[0] = Vector3d(k * 1.1, 90.0 + k / 3.0, -k * 0.7);
    key.interpolation = static_cast<KeyInterpolation>(k % 3);
    key.ease_in = k == 1;
    key.ease_out = k == 2;
    c.keys.push_back(key);
  }
  return c;
}

std::string error_of(const std::string& text, const fs::path& path) {
  return testing::input_error_of([&] { parse_project(text, path); });
}

TEST(Project, SaveAndLoadGiveTheSameKeys) {
  TempDir dir;
  const Character c = builtin_character();
  const RawPoseKeys keys = some_keys(c.skeleton);
  write_project(dir / "p.json", "builtin:", c.skeleton, keys);
  const Project p = read_project(dir / "p.json");
  EXPECT_EQ(p.character_spec, "builtin:");
  EXPECT_EQ(p.character.skeleton.joint_count(), c.skeleton.joint_count());
  EXPECT_EQ(p.clip.name, keys.name);
  EXPECT_EQ(p.clip.length, keys.length);
  EXPECT_EQ(p.clip.fps, keys.fps);
  EXPECT_EQ(p.clip.loop, keys.loop);
  ASSERT_EQ(p.clip.keys.size(), keys.keys.size());
  for (std::size_t k = 0; k < keys.keys.size(); ++k) {
    const PoseKey& a = keys.keys[k];
    const PoseKey& b = p.clip.keys[k];
    EXPECT_EQ(a.time, b.time);
    EXPECT_EQ(a.interpolation, b.interpolation);
    EXPECT_EQ(a.ease_in, b.ease_in);
    EXPECT_EQ(a.ease_out, b.ease_out);
    for (int j = 0; j < c.skeleton.joint_count(); ++j) {
      EXPECT_EQ(a.pose.rotations[j].coeffs(), b.pose.rotations[j].coeffs()) << k << " " << j;  // bit for bit
      EXPECT_EQ(a.pose.translations[j], b.pose.translations[j]) << k << " " << j;
    }
  }
  // Saving what was loaded writes the same file.
  EXPECT_EQ(format_project(dir / "p.json", p.character_spec, p.character.skeleton, p.clip), read_file(dir / "p.json"));
}

TEST(Project, TheCharacterPathIsRelativeToTheProject) {
  TempDir dir;
  const Character c = builtin_character();
  fs::create_directories(dir / "projects");
  write_bvh(dir / "walker.bvh", c.skeleton, *c.clips[0].channels());
  write_project(dir / "projects/p.json", (dir / "walker.bvh").string(), c.skeleton, some_keys(c.skeleton));
  EXPECT_NE(read_file(dir / "projects/p.json").find("\"character\": \"../walker.bvh\""), std::string::npos);
  const Project p = read_project(dir / "projects/p.json");
  EXPECT_EQ(p.character_spec, "../walker.bvh");
  EXPECT_EQ(p.character.skeleton.joint_count(), c.skeleton.joint_count());
  // open_document opens a project as its character with the keys as the first clip, the mocap after it, and
  // the keys with the character resolved from the working folder.
  const Document document = open_document((dir / "projects/p.json").string());
  const Character& with_keys = document.character;
  ASSERT_EQ(with_keys.clips.size(), 2u);
  ASSERT_NE(with_keys.clips[0].tracks(), nullptr);
  EXPECT_DOUBLE_EQ(with_keys.clips[0].duration(), 3.0);
  EXPECT_NE(with_keys.clips[1].channels(), nullptr);
  EXPECT_EQ(with_keys.source, (dir / "projects/p.json").string());
  ASSERT_TRUE(document.project.has_value());
  EXPECT_EQ(fs::path(document.project->character_spec), dir / "walker.bvh");
  EXPECT_EQ(document.project->clip.keys.size(), p.clip.keys.size());
}

TEST(Document, CharacterFilesAreNoProjects) {
  TempDir dir;
  const Character c = builtin_character();
  write_bvh(dir / "walker.BVH", c.skeleton, *c.clips[0].channels());
  const Document document = open_document((dir / "walker.BVH").string());
  EXPECT_FALSE(document.project.has_value());
  EXPECT_EQ(document.character.skeleton.joint_count(), c.skeleton.joint_count());
  EXPECT_FALSE(open_document("builtin:").project.has_value());
}

TEST(Document, UnknownKindsNameWhatIsRead) {
  EXPECT_EQ(testing::input_error_of([] { open_document("walk.xyz"); }),
            "walk.xyz: expected a file ending in .bvh, .gltf, .glb, .fbx, .dae or .json (an animation project), or "
            "\"builtin:\", found \".xyz\"");
  // load_character reads character files only: a project is a layer above it.
  EXPECT_THROW(load_character("p.json"), InputError);
  EXPECT_TRUE(is_project_spec("a/P.JSON"));
  EXPECT_FALSE(is_project_spec("a.json.bvh"));
}

// A root and a child joint named `root` and `child` (any bytes), as a one-frame BVH file.
std::string two_joint_bvh(const std::string& root, const std::string& child) {
  return "HIERARCHY\nROOT " + root +
         "\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n JOINT " +
         child +
         "\n {\n  OFFSET 0 -10 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 -10 0\n"
         "  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0 0 0 0 0 0 0\n";
}

void expect_same_rotations(const RawPoseKeys& a, const RawPoseKeys& b) {
  ASSERT_EQ(a.keys.size(), b.keys.size());
  for (std::size_t k = 0; k < a.keys.size(); ++k)
    for (int j = 0; j < 2; ++j)
      EXPECT_EQ(a.keys[k].pose.rotations[j].coeffs(), b.keys[k].pose.rotations[j].coeffs()) << k << " " << j;
}

TEST(Project, JointNamesThatAreNotUtf8RoundTripExactly) {
  TempDir dir;
  // Latin-1 names, as some exporters write them, that differ only in their stray bytes (with U+FFFD for
  // those, both would read "A\uFFFD").
  write_file_atomically(dir / "latin1.bvh", two_joint_bvh("A\xFC", "A\xE9"));
  const Character c = load_character((dir / "latin1.bvh").string());
  ASSERT_EQ(c.skeleton.joint(1).name, "A\xE9");
  const RawPoseKeys keys = some_keys(c.skeleton);
  write_project(dir / "p.json", (dir / "latin1.bvh").string(), c.skeleton, keys);
  const std::string text = read_file(dir / "p.json");
  EXPECT_NE(text.find(R"("A\\xFC": {"rotation")"), std::string::npos) << text;
  EXPECT_NE(text.find(R"("A\\xE9": {"rotation")"), std::string::npos) << text;
  const Project p = read_project(dir / "p.json");
  expect_same_rotations(p.clip, keys);
  // Saving what was loaded writes the same file.
  EXPECT_EQ(format_project(dir / "p.json", resolve_character_spec(dir / "p.json", p.character_spec),
                           p.character.skeleton, p.clip),
            text);
}

TEST(Project, JointNamesThatAreNotUtf8StillFindTheirJoints) {
  TempDir dir;
  // Files written before the escape hold U+FFFD (EF BF BD) for the stray bytes.
  write_file_atomically(dir / "latin1.bvh", two_joint_bvh("H\xFC"
                                                          "fte",
                                                          "Kn\xE9"
                                                          "e"));
  const Character c = load_character((dir / "latin1.bvh").string());
  ASSERT_EQ(c.skeleton.joint(1).name,
            "Kn\xE9"
            "e");
  const RawPoseKeys keys = some_keys(c.skeleton);
  std::string text = format_project(dir / "p.json", (dir / "latin1.bvh").string(), c.skeleton, keys);
  for (const std::string escaped : {R"(\\xFC)", R"(\\xE9)"})
    for (std::size_t at = text.find(escaped); at != std::string::npos; at = text.find(escaped, at))
      text.replace(at, escaped.size(), "\xEF\xBF\xBD");
  ASSERT_NE(text.find("\"Kn\xEF\xBF\xBD"
                      "e\""),
            std::string::npos)
      << text;
  write_file_atomically(dir / "p.json", text);
  const Project p = read_project(dir / "p.json");
  expect_same_rotations(p.clip, keys);
}

TEST(Project, HandWrittenKeysTakeEulerAnglesAndTheRestPose) {
  const std::string text = R"({"format": "marionette-keys", "version": 1, "character": "builtin:", "length": 2,
    "keys": [{"time": 1, "joints": {"LeftArm": {"euler": [90, 0, 0]}}},
             {"time": 0.5, "interpolation": "linear", "ease_in": true}]})";
  const Project p = parse_project(text, "hand.json");
  ASSERT_EQ(p.clip.keys.size(), 2u);
  EXPECT_EQ(p.clip.keys[0].time, 0.5);  // sorted
  EXPECT_EQ(p.clip.keys[0].interpolation, KeyInterpolation::Linear);
  EXPECT_TRUE(p.clip.keys[0].ease_in);
  EXPECT_EQ(p.clip.keys[1].interpolation, KeyInterpolation::Spline);
  EXPECT_EQ(p.clip.fps, 30.0);
  EXPECT_FALSE(p.clip.loop);
  const int arm = *p.character.skeleton.find("LeftArm");
  EXPECT_TRUE(p.clip.keys[1].pose.rotations[arm].isApprox(
      Quaterniond(Eigen::AngleAxisd(kPi / 2, Vector3d::UnitZ()))));  // ZXY: the first angle is z
  EXPECT_TRUE(p.clip.keys[1].pose.translations[0].isApprox(Vector3d(0, 95, 0)));
}

TEST(Project, BrokenFilesGiveClearErrors) {
  const std::string head = R"({"format": "marionette-keys", "version": 1, "character": "builtin:", "length": 2, )";
  EXPECT_EQ(error_of("{\n  \"format\": \"marionette-keys\",\n  \"version\": 1,,\n}", "a.json")
                .rfind("a.json:3:16: expected JSON, found \",\"", 0),
            0u)
      << error_of("{\n  \"format\": \"marionette-keys\",\n  \"version\": 1,,\n}", "a.json");
  EXPECT_EQ(error_of("{\"format\": \"marionette-keys\"", "a.json")
                .rfind("a.json:1:29: expected JSON, found the end of the file", 0),
            0u)
      << error_of("{\"format\": \"marionette-keys\"", "a.json");
  EXPECT_EQ(error_of(R"({"format": "marionette-keys", "version": 7, "keys": []})", "new.json"),
            "new.json: made by a newer Marionette (version 7), this one reads version 1");
  EXPECT_EQ(error_of(R"({"format": "gltf", "version": 1})", "a.json"),
            "a.json: format: expected \"marionette-keys\", found the string \"gltf\"");
  EXPECT_EQ(error_of(head + R"("keys": 3})", "a.json"), "a.json: keys: expected an array of keys, found 3 (number)");
  EXPECT_EQ(error_of(head + R"("keys": [{"joints": {}}]})", "a.json"),
            "a.json: keys[0]: expected a field \"time\", found none");
  EXPECT_EQ(error_of(head + R"("keys": [{"time": 0, "joints": {"Tail": {}}}]})", "a.json"),
            "a.json: keys[0].joints.Tail: expected a joint of builtin:, found \"Tail\"");
  EXPECT_EQ(error_of(head + R"("keys": [{"time": 0, "joints": {"Hips": {"rotation": [0, 0, 1]}}}]})", "a.json"),
            "a.json: keys[0].joints.Hips.rotation: expected an array of 4 numbers, found an array of 3");
  EXPECT_EQ(error_of(head + R"("keys": [{"time": 0, "joints": {"Hips": {"translation": [0, "up", 1]}}}]})", "a.json"),
            "a.json: keys[0].joints.Hips.translation[1]: expected a number, found the string \"up\"");
  EXPECT_EQ(error_of(head + R"("keys": [{"time": 0, "interpolation": "bezier"}]})", "a.json"),
            "a.json: keys[0].interpolation: expected \"step\", \"linear\" or \"spline\", found the string \"bezier\"");
  EXPECT_EQ(error_of(head + R"("keys": [{"time": -1}]})", "a.json"),
            "a.json: keys[0].time: expected a time in [0, 86400] seconds, found -1 (number)");
  EXPECT_EQ(error_of(R"({"format": "marionette-keys", "version": 1, "character": "builtin:", "keys": []})", "a.json"),
            "a.json: (top): expected a field \"length\", found none");
  EXPECT_EQ(
      error_of(R"({"format": "marionette-keys", "version": 1, "character": "other.json", "length": 1, "keys": []})",
               "d/a.json"),
      "d/a.json: character: expected a character file (.bvh, .gltf, .glb, .fbx, .dae) or \"builtin:\", found "
      "\"other.json\"");
  EXPECT_EQ(error_of("[1, 2]", "a.json"), "a.json: (top): expected a project object, found an array of 2");
  EXPECT_NE(error_of("\xff\xfe", "a.json").find("a.json:1:1: expected JSON"), std::string::npos);
  EXPECT_THROW(read_project("/nonexistent/p.json"), InputError);
}

TEST(Project, DeeplyNestedValuesAreRefusedBeforeTheyAreParsed) {
  // A key or the character given as 100000 nested arrays: the message's dump() would recurse that deep.
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string head = R"({"format": "marionette-keys", "version": 1, "character": "builtin:", "length": 2, )";
  EXPECT_EQ(error_of(head + R"("keys": )" + deep + "}", "a.json"),
            fmt::format("a.json:1:{}: expected at most 512 levels of nesting, found more", head.size() + 9 + 511));
  EXPECT_EQ(error_of(R"({"character": )" + deep + "}", "a.json"),
            "a.json:1:526: expected at most 512 levels of nesting, found more");
}

TEST(Project, TheExampleTurns350DegreesTheWayItsKeysGo) {
  const Project p = read_project(testing::test_data("../../examples/builtin_wave.json"));
  EXPECT_GE(p.clip.keys.size(), 6u);
  EXPECT_GE(p.clip.duration(), 5.0);
  double previous = 0.0;
  const PoseKeysAnimation animation = PoseKeysBuilder{}(p.character.skeleton, p.clip);
  Pose pose(p.character.skeleton.joint_count());
  for (double t = 0.0; t <= p.clip.duration(); t += 1.0 / 30.0) {
    PoseKeysSamplingJob{&animation, t, &pose}.run();
    const Quaterniond& q = pose.rotations[0];
    const double yaw = unwrap_angle(2.0 * std::atan2(q.y(), q.w()) / kDegreesToRadians, previous, 360.0);
    EXPECT_GE(yaw, previous - 1e-9) << t;
    previous = yaw;
  }
  EXPECT_NEAR(previous, 350.0, 1e-6);
}

}  // namespace
}  // namespace marionette

namespace marionette {
namespace {

constexpr std::string_view kHead =
    R"({"format": "marionette-keys", "version": 1, "character": "builtin:", "length": 2, )";

// `count` keys as JSON, key k at time(k), no joints: each takes the rest pose.
std::string keys_json(std::size_t count, double (*time)(std::size_t)) {
  std::string out = "\"keys\": [";
  for (std::size_t k = 0; k < count; ++k) out += fmt::format("{}{{\"time\": {}}}", k == 0 ? "" : ",", time(k));
  return out + "]}";
}

TEST(ProjectHostile, ACharacterThatIsAProjectIsRefusedInAnySpelling) {
  const TempDir dir;
  for (const std::string name : {"self.json", "self.JSON", "SELF.Json"}) {
    const fs::path path = dir / name;
    write_file_atomically(path, fmt::format(R"({{"format": "marionette-keys", "version": 1, "character": "{}", )"
                                            R"("length": 1, "keys": []}})",
                                            name));
    EXPECT_EQ(testing::input_error_of([&] { read_project(path); }),
              fmt::format("{}: character: expected a character file (.bvh, .gltf, .glb, .fbx, .dae) or "
                          "\"builtin:\", found the project itself, \"{}\"",
                          path.string(), name));
  }
  // Another project, in capitals: no chain of projects either.
  EXPECT_EQ(
      error_of(R"({"format": "marionette-keys", "version": 1, "character": "other.JSON", "length": 1, "keys": []})",
               "a.json"),
      "a.json: character: expected a character file (.bvh, .gltf, .glb, .fbx, .dae) or \"builtin:\", found "
      "\"other.JSON\"");
}

TEST(ProjectHostile, AnEmptyCharacterOrOneWithANulNamesTheField) {
  EXPECT_EQ(
      error_of(R"({"format": "marionette-keys", "version": 1, "character": "", "length": 1, "keys": []})", "d/a.json"),
      "d/a.json: character: expected a character file (.bvh, .gltf, .glb, .fbx, .dae) or \"builtin:\", found "
      "the string \"\"");
  const std::string message = error_of(
      R"({"format": "marionette-keys", "version": 1, "character": "a\u0000b.bvh", "length": 1, "keys": []})", "a.json");
  EXPECT_EQ(message,
            "a.json: character: expected a character file (.bvh, .gltf, .glb, .fbx, .dae) or \"builtin:\", "
            "found the string \"a\\u0000b.bvh\"");
}

TEST(ProjectHostile, NumbersPastADoubleGiveTheirLineAndColumn) {
  EXPECT_EQ(error_of("{\"format\": \"marionette-keys\", \"version\": 1,\n \"length\": 1e999}", "a.json"),
            "a.json:2:12: expected a number in the range of a double, found \"1e999\"");
  // The same digits inside a string earlier on are not the number.
  EXPECT_EQ(error_of("{\"name\": \"1e999\",\n \"length\": 1e999}", "a.json"),
            "a.json:2:12: expected a number in the range of a double, found \"1e999\"");
  const std::string digits(400, '7');
  EXPECT_EQ(error_of("{\"length\": " + digits + "}", "a.json"),
            "a.json:1:12: expected a number in the range of a double, found \"777777777777777777777...\"");
}

TEST(ProjectHostile, TranslationsAndRotationsThatWouldOverflowAreRefusedWhereWritten) {
  const std::string head(kHead);
  EXPECT_EQ(error_of(head + R"("keys": [{"time": 0, "joints": {"Hips": {"translation": [0, 1e308, 0]}}}]})", "a.json"),
            "a.json: keys[0].joints.Hips.translation: expected a translation within 1e+09 units, found an array of 3");
  // Named by the key's index as written (keys are sorted afterwards) and the joint's name.
  EXPECT_EQ(error_of(head + R"("keys": [{"time": 1}, {"time": 0, "joints": {"Spine": {"rotation": [0, 0, 0, 0]}}}]})",
                     "a.json"),
            "a.json: keys[1].joints.Spine.rotation: expected a unit quaternion x y z w, found an array of 4");
  // Components near the largest double normalise without overflowing to NaN.
  const Project p = parse_project(
      head + R"("keys": [{"time": 0, "joints": {"Hips": {"rotation": [0, 0, 1e308, 1e308]}}}]})", "a.json");
  EXPECT_NEAR(p.clip.keys[0].pose.rotations[0].z(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(p.clip.keys[0].pose.rotations[0].w(), std::sqrt(0.5), 1e-12);
}

TEST(ProjectHostile, KeyCountsAreBoundedBeforeAnyPoseIsMade) {
  const std::string head(kHead);
  const std::string too_many =
      error_of(head + keys_json(kMaxProjectKeys + 1, [](std::size_t) { return 0.0; }), "a.json");
  EXPECT_EQ(too_many, fmt::format("a.json: keys: expected at most {} keys, found an array of {}", kMaxProjectKeys,
                                  kMaxProjectKeys + 1));
  // keys times joints: a large skeleton takes fewer keys.
  const TempDir dir;
  std::string bvh = "HIERARCHY\nROOT j\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  constexpr int kJoints = 5001;
  for (int j = 1; j < kJoints; ++j) bvh += "JOINT j\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
  for (int j = 0; j < kJoints; ++j) bvh += "}\n";
  write_file_atomically(dir / "tall.bvh", bvh + "MOTION\nFrames: 0\nFrame Time: 0.1\n");
  const std::string project = R"({"format": "marionette-keys", "version": 1, "character": "tall.bvh", "length": 2, )" +
                              keys_json(20000, [](std::size_t) { return 0.0; });
  EXPECT_EQ(error_of(project, dir / "p.json"),
            fmt::format("{}: keys: expected at most 2000000 joint poses (keys times joints; 399 keys for 5001 joints), "
                        "found an array of 20000",
                        (dir / "p.json").string()));
}

TEST(ProjectHostile, ManyKeysLoadAndSampleInTimeLinearInTheirCount) {
  // As many keys 1 ms apart as the built-in character may have: sampling them used to check every key at
  // every sample (20 000 samples).
  const std::size_t count = kMaxProjectJointPoses / builtin_character().skeleton.joint_count();
  const std::string text = std::string(kHead).replace(std::string(kHead).find("2,"), 2, "200,") +
                           keys_json(count, [](std::size_t k) { return static_cast<double>(k) * 1e-3; });
  const TempDir dir;
  write_file_atomically(dir / "many.json", text);
  const Document document = open_document((dir / "many.json").string());
  EXPECT_EQ(document.character.clips.size(), builtin_character().clips.size() + 1);
  EXPECT_EQ(document.project->clip.keys.size(), count);
}

}  // namespace
}  // namespace marionette
