// .mmdb files: a small database on the built-in character's skeleton read back field by field, atomic
// writes, and each class of error: not a database, another version, a damaged payload, one that does not
// verify, and payloads (built through the FlatBuffers object API) that break one invariant each.
#include <sys/resource.h>

#include <csignal>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "marionette/animation/clip.hpp"
#include "marionette/character/builtin.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/motion_database_file.hpp"
#include "marionette/io/motion_database_generated.h"
#include "support/input_error.hpp"
#include "support/program.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using testing::input_error_of;

// Three ranges (walk, a mirrored run in style "old", a stand) of the built-in walk's frames.
MotionDatabase small_database() {
  const Character character = builtin_character();
  MotionDatabase db;
  db.skeleton = character.skeleton;
  db.map = detect_humanoid_map(db.skeleton, rest_pose(db.skeleton)).map;
  db.fps = 30;
  db.cm_per_unit = 1;
  db.leg_length = 86;
  db.styles = {"normal", "old"};
  db.ranges = {{"walk_01", 0, 4, Gait::Walk, 0, false},
               {"run_old_02", 4, 7, Gait::Run, 1, true},
               {"idle", 7, 10, Gait::Stand, 0, false}};
  const ClipPlayer player(db.skeleton, character.clips.front());
  Pose pose(db.skeleton.joint_count());
  for (const MotionRange& range : db.ranges) {
    for (int f = range.begin; f < range.end; ++f) {
      player.sample(f / db.fps, WrapMode::Loop, pose);
      for (int j = 0; j < db.skeleton.joint_count(); ++j) {
        db.rotations.push_back(pose.rotations[j].cast<float>());
        db.translations.push_back(pose.translations[j].cast<float>());
      }
      db.root_positions.emplace_back(static_cast<float>(f), 0.0f, 2.0f * static_cast<float>(f));
      db.root_facings.emplace_back(Eigen::AngleAxisf(0.1f * static_cast<float>(f), Eigen::Vector3f::UnitY()));
      db.contacts.push_back(static_cast<std::uint8_t>(f % 4));
      db.tags.push_back(gait_bit(range.gait) | style_tag(range.style));
      for (int i = 0; i < kFeatureCount; ++i)
        db.raw_features.push_back(std::sin(0.3f * static_cast<float>(f * kFeatureCount + i)));
    }
  }
  for (int i = 0; i < kFeatureCount; ++i) {
    db.feature_mean[i] = 0.01f * static_cast<float>(i);
    db.feature_deviation[i] = 1.0f + 0.1f * static_cast<float>(i);
  }
  return db;
}

const std::string& small_file() {
  static const std::string bytes = format_motion_database(small_database());
  return bytes;
}

void expect_equal(const MotionDatabase& a, const MotionDatabase& b) {
  ASSERT_EQ(a.skeleton.joint_count(), b.skeleton.joint_count());
  for (int j = 0; j < a.skeleton.joint_count(); ++j) {
    const Joint &x = a.skeleton.joint(j), &y = b.skeleton.joint(j);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.offset, y.offset);
    EXPECT_EQ(x.rest_rotation.coeffs(), y.rest_rotation.coeffs());
    EXPECT_EQ(x.rest_scale, y.rest_scale);
  }
  ASSERT_EQ(a.skeleton.end_sites().size(), b.skeleton.end_sites().size());
  for (std::size_t s = 0; s < a.skeleton.end_sites().size(); ++s) {
    EXPECT_EQ(a.skeleton.end_sites()[s].parent, b.skeleton.end_sites()[s].parent);
    EXPECT_EQ(a.skeleton.end_sites()[s].offset, b.skeleton.end_sites()[s].offset);
  }
  EXPECT_EQ(a.map.roles, b.map.roles);
  EXPECT_EQ(a.fps, b.fps);
  EXPECT_EQ(a.cm_per_unit, b.cm_per_unit);
  EXPECT_EQ(a.leg_length, b.leg_length);
  EXPECT_EQ(a.styles, b.styles);
  ASSERT_EQ(a.ranges.size(), b.ranges.size());
  for (std::size_t i = 0; i < a.ranges.size(); ++i) {
    EXPECT_EQ(a.ranges[i].name, b.ranges[i].name);
    EXPECT_EQ(a.ranges[i].begin, b.ranges[i].begin);
    EXPECT_EQ(a.ranges[i].end, b.ranges[i].end);
    EXPECT_EQ(a.ranges[i].gait, b.ranges[i].gait);
    EXPECT_EQ(a.ranges[i].style, b.ranges[i].style);
    EXPECT_EQ(a.ranges[i].mirrored, b.ranges[i].mirrored);
  }
  ASSERT_EQ(a.rotations.size(), b.rotations.size());
  for (std::size_t i = 0; i < a.rotations.size(); ++i) EXPECT_EQ(a.rotations[i].coeffs(), b.rotations[i].coeffs());
  EXPECT_EQ(a.translations, b.translations);
  EXPECT_EQ(a.root_positions, b.root_positions);
  ASSERT_EQ(a.root_facings.size(), b.root_facings.size());
  for (std::size_t i = 0; i < a.root_facings.size(); ++i)
    EXPECT_EQ(a.root_facings[i].coeffs(), b.root_facings[i].coeffs());
  EXPECT_EQ(a.contacts, b.contacts);
  EXPECT_EQ(a.tags, b.tags);
  EXPECT_EQ(a.raw_features, b.raw_features);
  EXPECT_EQ(a.feature_mean, b.feature_mean);
  EXPECT_EQ(a.feature_deviation, b.feature_deviation);
}

std::string error_of(std::string_view bytes) {
  return input_error_of([&] { parse_motion_database(bytes, "walk.mmdb"); });
}

// The small file with its payload unpacked, changed and packed again, under a fresh header.
std::string changed(const std::function<void(mmdb::DatabaseT&)>& change) {
  const std::string payload = small_file().substr(kMotionDatabaseHeaderSize);
  const std::unique_ptr<mmdb::DatabaseT> db = mmdb::UnPackDatabase(payload.data());
  change(*db);
  flatbuffers::FlatBufferBuilder fbb;
  fbb.Finish(mmdb::Database::Pack(fbb, db.get()));
  return motion_database_file(std::string_view(reinterpret_cast<const char*>(fbb.GetBufferPointer()), fbb.GetSize()));
}

std::string changed_error(const std::function<void(mmdb::DatabaseT&)>& change) { return error_of(changed(change)); }

TEST(MotionDatabaseFile, RoundTripsEveryField) {
  const MotionDatabase db = small_database();
  ASSERT_FALSE(db.skeleton.end_sites().empty());
  const MotionDatabase read = parse_motion_database(small_file(), "walk.mmdb");
  expect_equal(read, db);
  EXPECT_EQ(format_motion_database(read), small_file());
  EXPECT_EQ(small_file().substr(0, 8), "MRNTMMDB");
  // An unchanged object-API round trip reads the same.
  expect_equal(parse_motion_database(changed([](mmdb::DatabaseT&) {}), "x.mmdb"), db);
}

TEST(MotionDatabaseFile, ReadsWhatItWritesAndWritesAtomically) {
  const testing::TempDir dir;
  const fs::path path = dir / "walk.mmdb";
  write_motion_database(path, small_database());
  expect_equal(read_motion_database(path), small_database());

  // A write past the file size limit fails and leaves the old file as it was, and no temporary file.
  MotionDatabase other = small_database();
  other.fps = 60;
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  ASSERT_GT(small_file().size(), 4096u);
  bool failed = false;
  try {
    write_motion_database(path, other);
  } catch (const OutputError&) {
    failed = true;
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous);
  EXPECT_TRUE(failed);
  EXPECT_EQ(read_file(path), small_file());
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);

  EXPECT_THROW(write_motion_database(dir / "missing" / "walk.mmdb", small_database()), OutputError);
  EXPECT_FALSE(fs::exists(dir / "missing"));
  // A database that breaks an invariant is a bug of its builder, not a file to write.
  other.ranges[1].begin = 5;
  EXPECT_THROW(write_motion_database(dir / "bad.mmdb", other), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "bad.mmdb"));

  fs::create_directory(dir / "folder.mmdb");
  EXPECT_EQ(input_error_of([&] { read_motion_database(dir / "folder.mmdb"); }),
            (dir / "folder.mmdb").string() + ": expected a file, found a folder");
}

TEST(MotionDatabaseFile, OtherFilesAreNamedByWhatTheyLookLike) {
  EXPECT_EQ(error_of(""), "walk.mmdb: expected a Marionette motion database (.mmdb), found an empty file");
  EXPECT_EQ(error_of("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition"),
            "walk.mmdb: expected a Marionette motion database (.mmdb), found a BVH file");
  EXPECT_EQ(error_of(std::string("glTF\x02\0\0\0", 8) + std::string(40, '\0')),
            "walk.mmdb: expected a Marionette motion database (.mmdb), found a glTF file (binary, .glb)");
  EXPECT_EQ(error_of("  {\"asset\": {\"version\": \"2.0\"}, \"nodes\": []}"),
            "walk.mmdb: expected a Marionette motion database (.mmdb), found a JSON file (a .gltf, a project?)");
  EXPECT_EQ(error_of("hello"),
            "walk.mmdb: expected a Marionette motion database (.mmdb), found 5 bytes that are not one");
  EXPECT_EQ(error_of(std::string(40, 'x')),
            "walk.mmdb: expected a Marionette motion database (.mmdb), found 40 bytes that are not one");
  EXPECT_EQ(error_of(small_file().substr(0, 20)),
            "walk.mmdb: expected a Marionette motion database (.mmdb), found a header cut short at 20 of 32 bytes");
}

TEST(MotionDatabaseFile, AnotherVersionOrFlagsAreRefused) {
  std::string bytes = small_file();
  bytes[8] = 2;
  EXPECT_EQ(error_of(bytes),
            "walk.mmdb: expected motion database version 1, found version 2 (rebuild it with "
            "`marionette match build`)");
  bytes = small_file();
  bytes[12] = 4;
  EXPECT_EQ(error_of(bytes), "walk.mmdb: expected motion database flags 0, found 0x4");
}

TEST(MotionDatabaseFile, ADamagedOrTruncatedPayloadFailsItsChecksum) {
  const std::string& file = small_file();
  const std::size_t payload = file.size() - kMotionDatabaseHeaderSize;
  const std::string truncated = file.substr(0, file.size() - 10);
  const std::string message = error_of(truncated);
  EXPECT_TRUE(message.starts_with(fmt::format("walk.mmdb: expected {} bytes of payload with checksum ", payload)))
      << message;
  EXPECT_NE(message.find(fmt::format(", found {} bytes with checksum ", payload - 10)), std::string::npos) << message;
  EXPECT_TRUE(message.ends_with(" (the file is damaged or truncated)")) << message;

  std::string flipped = file;
  flipped[kMotionDatabaseHeaderSize + payload / 2] ^= 0x10;
  const std::string flipped_message = error_of(flipped);
  EXPECT_NE(flipped_message.find(fmt::format(", found {} bytes with checksum ", payload)), std::string::npos)
      << flipped_message;
  EXPECT_TRUE(flipped_message.ends_with("(the file is damaged or truncated)"));
  EXPECT_EQ(error_of(file + "x").find("walk.mmdb: expected"), 0u);
}

TEST(MotionDatabaseFile, APayloadThatDoesNotVerifyIsRefused) {
  EXPECT_EQ(error_of(motion_database_file("not a flatbuffer")),
            "walk.mmdb: expected a FlatBuffers payload of motion_database.fbs, found 16 bytes that do not verify");
  EXPECT_EQ(error_of(motion_database_file("")),
            "walk.mmdb: expected a FlatBuffers payload of motion_database.fbs, found 0 bytes that do not verify");
  // A verified payload read from an odd address (a view into other memory) reads the same.
  const std::string shifted = "x" + small_file();
  expect_equal(parse_motion_database(std::string_view(shifted).substr(1), "x.mmdb"), small_database());
}

// The fuzzer's seed (4 joints, 3 ranges over 4 frames, 2.5 KB: under its -max_len), written once by a
// throwaway program; a format change that breaks it shows here.
TEST(MotionDatabaseFile, TheFuzzSeedReads) {
  const MotionDatabase db =
      read_motion_database(MARIONETTE_TEST_DATA_DIR "/../../fuzz/seeds/motion_database/tiny.mmdb");
  EXPECT_EQ(db.frame_count(), 4);
  EXPECT_EQ(db.joint_count(), 4);
  EXPECT_EQ(db.ranges.size(), 3u);
}

// The small database packed by hand with storage the object API never shares: `ranges` offsets to the first
// range's table and `styles` to one string `style`.
std::string shared_file(std::size_t ranges, std::size_t styles, const std::string& style) {
  const std::string payload = small_file().substr(kMotionDatabaseHeaderSize);
  const std::unique_ptr<mmdb::DatabaseT> t = mmdb::UnPackDatabase(payload.data());
  flatbuffers::FlatBufferBuilder fbb;
  std::vector<flatbuffers::Offset<mmdb::Joint>> joints;
  for (const auto& joint : t->joints) joints.push_back(mmdb::Joint::Pack(fbb, joint.get()));
  std::vector<flatbuffers::Offset<mmdb::EndSite>> sites;
  for (const auto& site : t->end_sites) sites.push_back(mmdb::EndSite::Pack(fbb, site.get()));
  std::vector<flatbuffers::Offset<mmdb::Role>> roles;
  for (const auto& role : t->roles) roles.push_back(mmdb::Role::Pack(fbb, role.get()));
  const std::vector<flatbuffers::Offset<mmdb::Range>> range(ranges, mmdb::Range::Pack(fbb, t->ranges[0].get()));
  const std::vector<flatbuffers::Offset<flatbuffers::String>> names(styles, fbb.CreateString(style));
  fbb.Finish(mmdb::CreateDatabase(
      fbb, fbb.CreateVector(joints), fbb.CreateVector(sites), fbb.CreateVector(roles), t->fps, t->cm_per_unit,
      t->leg_length, fbb.CreateVector(names), fbb.CreateVector(range), fbb.CreateVector(t->rotations),
      fbb.CreateVector(t->translations), fbb.CreateVector(t->root_positions), fbb.CreateVector(t->root_facings),
      fbb.CreateVector(t->contacts), fbb.CreateVector(t->tags), fbb.CreateVector(t->raw_features),
      fbb.CreateVector(t->feature_mean), fbb.CreateVector(t->feature_deviation)));
  return motion_database_file(std::string_view(reinterpret_cast<const char*>(fbb.GetBufferPointer()), fbb.GetSize()));
}

TEST(MotionDatabaseFile, StorageSharedBetweenFieldsIsRefused) {
  // What reads is what the file holds, not a multiple of it.
  EXPECT_EQ(error_of(shared_file(11, 1, "normal")),
            "walk.mmdb: ranges: expected at most one range per frame (10), found 11");
  EXPECT_EQ(error_of(shared_file(1, 3, std::string(20000, 's'))),
            "walk.mmdb: styles[1]: expected fields that share no storage, found more bytes of fields than the payload "
            "holds");
  // Shared but within the payload: the checks after reading say what is wrong.
  EXPECT_EQ(error_of(shared_file(1, 2, "normal")),
            "walk.mmdb: styles[1]: expected a name no style before has, found \"normal\"");
}

TEST(MotionDatabaseFile, EachBrokenInvariantNamesItsField) {
  using DB = mmdb::DatabaseT;
  EXPECT_EQ(changed_error([](DB& d) { d.ranges[1]->begin = 5; }),
            "walk.mmdb: ranges[1].begin: expected 4, where ranges[0] ends, found 5");
  EXPECT_EQ(changed_error([](DB& d) { d.ranges[0]->begin = 1; }),
            "walk.mmdb: ranges[0].begin: expected 0, the first frame, found 1");
  EXPECT_EQ(changed_error([](DB& d) { d.ranges[2]->end = 9; }),
            "walk.mmdb: ranges[2].end: expected 10, the frame count (the ranges cover every frame), found 9");
  EXPECT_EQ(changed_error([](DB& d) { d.ranges[1]->end = 4; }),
            "walk.mmdb: ranges[1].end: expected more than its begin, 4, found 4");
  EXPECT_EQ(changed_error([](DB& d) { d.ranges[1]->end = 11; }),
            "walk.mmdb: ranges[1].end: expected at most 10, the frame count, found 11");
  EXPECT_EQ(changed_error([](DB& d) { d.ranges.clear(); }),
            "walk.mmdb: ranges: expected at least one range, found none");
  EXPECT_EQ(changed_error([](DB& d) { d.ranges[1]->gait = 7; }),
            "walk.mmdb: ranges[1].gait: expected a gait below 7, found 7");
  EXPECT_EQ(changed_error([](DB& d) { d.ranges[1]->style = 2; }),
            "walk.mmdb: ranges[1].style: expected a style index below 2, found 2");
  EXPECT_EQ(changed_error([](DB& d) { d.tags[5] = gait_bit(Gait::Walk) | style_tag(1); }),
            "walk.mmdb: tags[5]: expected 0x104 (gait run, style 1 of ranges[1]), found 0x102");
  EXPECT_EQ(changed_error([](DB& d) { d.raw_features[40] = NAN; }),
            "walk.mmdb: raw_features[40]: expected a finite number, found nan");
  EXPECT_EQ(changed_error([](DB& d) { d.feature_deviation[3] = 0; }),
            "walk.mmdb: feature_deviation[3]: expected a finite number above 0, found 0");
  EXPECT_EQ(changed_error([](DB& d) { d.feature_mean[26] = INFINITY; }),
            "walk.mmdb: feature_mean[26]: expected a finite number, found inf");
  EXPECT_EQ(changed_error([](DB& d) { d.feature_mean.pop_back(); }),
            "walk.mmdb: feature_mean: expected 27 numbers, one per feature, found 26");
  EXPECT_EQ(changed_error([](DB& d) {
              std::copy_n(std::array{2.0f, 0.0f, 0.0f, 1.0f}.begin(), 4, &d.rotations[4 * 30]);
            }),
            "walk.mmdb: rotations[30]: expected a unit quaternion (norm within 0.001 of 1), found one of norm "
            "2.23606797749979");
  EXPECT_EQ(changed_error([](DB& d) { std::fill_n(&d.translations[6], 3, NAN); }),
            "walk.mmdb: translations[2]: expected finite numbers, found (nan, nan, nan)");
  EXPECT_EQ(changed_error([](DB& d) { d.root_positions[4] = -INFINITY; }),
            "walk.mmdb: root_positions[1]: expected finite numbers, found (1, -inf, 2)");
  EXPECT_EQ(changed_error([](DB& d) { d.root_facings = std::vector<float>(40, 0.5f); }),
            "walk.mmdb: root_facings[0]: expected a rotation about +Y (x and z within 0.001 of 0), found x 0.5, z 0.5");
  EXPECT_EQ(changed_error([](DB& d) { d.contacts[9] = 4; }),
            "walk.mmdb: contacts[9]: expected bits 0 and 1 only (the left and right foot), found 0x4");
  EXPECT_EQ(changed_error([](DB& d) { d.fps = 0; }),
            "walk.mmdb: fps: expected a number above 0 and at most 1000, found 0");
  EXPECT_EQ(changed_error([](DB& d) { d.fps = NAN; }),
            "walk.mmdb: fps: expected a number above 0 and at most 1000, found nan");
  EXPECT_EQ(changed_error([](DB& d) { d.cm_per_unit = -1; }),
            "walk.mmdb: cm_per_unit: expected a finite number above 0, found -1");
  EXPECT_EQ(changed_error([](DB& d) { d.styles[1] = "normal"; }),
            "walk.mmdb: styles[1]: expected a name no style before has, found \"normal\"");
  EXPECT_EQ(changed_error([](DB& d) { d.styles.clear(); }), "walk.mmdb: styles: expected 1 to 25 styles, found 0");
}

TEST(MotionDatabaseFile, ArraysOfTheWrongLengthAreRefused) {
  using DB = mmdb::DatabaseT;
  EXPECT_EQ(changed_error([](DB& d) { d.rotations.resize(d.rotations.size() - 4); }),
            "walk.mmdb: rotations: expected 220 rotations (10 frames x 22 joints), found 219");
  EXPECT_EQ(changed_error([](DB& d) { d.rotations.pop_back(); }),
            "walk.mmdb: rotations: expected x, y, z, w per quaternion (a multiple of 4 numbers), found 879");
  EXPECT_EQ(changed_error([](DB& d) { d.translations.resize(3 * 230); }),
            "walk.mmdb: translations: expected 220 translations (10 frames x 22 joints), found 230");
  EXPECT_EQ(changed_error([](DB& d) { d.root_positions.resize(3 * 11); }),
            "walk.mmdb: rotations: expected 242 rotations (11 frames x 22 joints), found 220");
  EXPECT_EQ(changed_error([](DB& d) { d.tags.pop_back(); }),
            "walk.mmdb: tags: expected 10 tags (one per frame), found 9");
  EXPECT_EQ(changed_error([](DB& d) { d.contacts.clear(); }),
            "walk.mmdb: contacts: expected 10 contacts (one per frame), found 0");
  EXPECT_EQ(changed_error([](DB& d) { d.raw_features.resize(270 - 27); }),
            "walk.mmdb: raw_features: expected 270 features (10 frames x 27), found 243");
  EXPECT_EQ(changed_error([](DB& d) { d.root_facings.resize(4 * 9); }),
            "walk.mmdb: root_facings: expected 10 facings (one per frame), found 9");
}

TEST(MotionDatabaseFile, TheSkeletonAndTheMapAreChecked) {
  using DB = mmdb::DatabaseT;
  EXPECT_EQ(changed_error([](DB& d) { d.joints[3]->name = d.joints[2]->name; }),
            "walk.mmdb: skeleton.joints[3].name: expected a name no joint before has, found \"Spine1\"");
  EXPECT_EQ(changed_error([](DB& d) { d.joints[4]->name.clear(); }),
            "walk.mmdb: skeleton.joints[4].name: expected a name, found an empty one");
  EXPECT_EQ(changed_error([](DB& d) { d.joints[2]->parent = 2; }),
            "walk.mmdb: skeleton.joints[2].parent: expected -1 or a joint before 2 (parents come first), found 2");
  EXPECT_EQ(changed_error([](DB& d) { d.joints[2]->offset.reset(); }),
            "walk.mmdb: skeleton.joints[2].offset: expected an offset, found none");
  EXPECT_EQ(changed_error([](DB& d) { d.joints[5]->rest_rotation = std::make_unique<mmdb::Quat>(0, 0, 0, 0.5); }),
            "walk.mmdb: skeleton.joints[5].rest_rotation: expected a unit quaternion (norm within 0.001 of 1), found "
            "one of norm 0.5");
  EXPECT_EQ(changed_error([](DB& d) { d.joints[1]->rest_scale = std::make_unique<mmdb::Vec3>(1, NAN, 1); }),
            "walk.mmdb: skeleton.joints[1].rest_scale: expected finite numbers, found (1, nan, 1)");
  EXPECT_EQ(changed_error([](DB& d) { d.end_sites[0]->parent = 22; }),
            "walk.mmdb: skeleton.end_sites[0].parent: expected a joint below 22, found 22");
  EXPECT_EQ(changed_error([](DB& d) {
              d.joints.clear();
              d.end_sites.clear();
            }),
            "walk.mmdb: skeleton.joints: expected at least one joint, found none");
  EXPECT_EQ(changed_error([](DB& d) { d.roles.pop_back(); }),
            "walk.mmdb: map.roles: expected 20 roles (one per humanoid role, some empty), found 19");
  EXPECT_EQ(changed_error([](DB& d) { d.roles[static_cast<int>(HumanoidRole::Head)]->joints.push_back(0); }),
            "walk.mmdb: map.head: expected one joint, found 2");
  EXPECT_EQ(changed_error([](DB& d) { d.roles[static_cast<int>(HumanoidRole::Neck)]->joints.push_back(0); }),
            "walk.mmdb: map.neck: expected a joint in no other role, found \"Hips\", already hips");
}

}  // namespace
}  // namespace marionette
