// read_assimp imports in a child process: files that crash assimp (issue 16) end as InputError, and the scene
// that comes back through the pipe is the one the import made.
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "marionette/assimp/assimp_reader.hpp"
#include "marionette/assimp/assimp_scene_wire.hpp"
#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "support/hostile_collada.hpp"
#include "support/program.hpp"
#include "support/shared_data.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

std::string error_of(const fs::path& path, const ChildLimits& limits = {}) {
  return testing::input_error_of([&] { read_assimp(path, limits); });
}

TEST(AssimpIsolation, HostileColladaFilesAreBadInput) {
  const TempDir dir;
  // The file each variant changes imports: a variant fails for its one change.
  write_file_atomically(dir / "base.dae", testing::collada({}));
  const AssimpScene base = read_assimp(dir / "base.dae");
  EXPECT_EQ(base.meshes.size(), 1u);
  // Each of these crashes assimp 5.2.5 in-process (SIGSEGV).
  for (const testing::HostileCollada& file : testing::hostile_collada_files()) {
    const fs::path path = dir / file.name;
    write_file_atomically(path, file.text);
    const std::string message = error_of(path);
    EXPECT_EQ(message.rfind(path.string() + ": expected a COLLADA file that assimp can import, found ", 0), 0u)
        << file.name << ": " << message;
  }
}

// Issue 16's sweep found assimp crashing on arnaud.fbx with two bytes flipped: whatever it does with such a
// file (a crash, an error, a changed scene) ends as an import or an InputError, here at 32 places across it.
TEST(AssimpIsolation, TwoFlippedBytesEndTheImportNotTheProgram) {
  MARIONETTE_REQUIRE_SHARED_DATA();
  const std::string original = read_file(testing::shared_data("skinned/other/ozz_pab/arnaud.fbx"));
  const TempDir dir;
  int refused = 0;
  for (std::size_t place = 0; place < 32; ++place) {
    std::string bytes = original;
    const std::size_t at = 27 + place * (bytes.size() - 28) / 32;  // past the FBX magic
    bytes[at] = static_cast<char>(~bytes[at]);
    bytes[at + 1] = static_cast<char>(~bytes[at + 1]);
    const fs::path path = dir / fmt::format("flipped_{}.fbx", at);
    write_file_atomically(path, bytes);
    const std::string message = error_of(path);
    if (message == testing::kNoError) continue;
    ++refused;
    EXPECT_EQ(message.rfind(path.string() + ": expected an FBX file that assimp can import, found ", 0), 0u) << message;
  }
  RecordProperty("refused", refused);
}

TEST(AssimpIsolation, TheSceneComesBackAsImported) {
  const fs::path path = testing::shared_data("skinned/other/ozz_pab/arnaud.fbx");
  const AssimpScene direct = import_assimp_in_process(path), isolated = read_assimp(path);
  ASSERT_EQ(isolated.skeleton.joint_count(), direct.skeleton.joint_count());
  for (int j = 0; j < direct.skeleton.joint_count(); ++j) {
    EXPECT_EQ(isolated.skeleton.joint(j).name, direct.skeleton.joint(j).name);
    EXPECT_EQ(isolated.skeleton.joint(j).parent, direct.skeleton.joint(j).parent);
    EXPECT_EQ(isolated.skeleton.joint(j).offset, direct.skeleton.joint(j).offset);
  }
  ASSERT_EQ(isolated.meshes.size(), direct.meshes.size());
  for (std::size_t m = 0; m < direct.meshes.size(); ++m) {
    EXPECT_EQ(isolated.meshes[m].positions, direct.meshes[m].positions);
    EXPECT_EQ(isolated.meshes[m].triangles, direct.meshes[m].triangles);
    EXPECT_EQ(isolated.meshes[m].joints, direct.meshes[m].joints);
    // The parent validates the mesh again, which may renormalise a weight in its last bit.
    ASSERT_EQ(isolated.meshes[m].weights.size(), direct.meshes[m].weights.size());
    for (std::size_t w = 0; w < direct.meshes[m].weights.size(); ++w)
      ASSERT_NEAR(isolated.meshes[m].weights[w], direct.meshes[m].weights[w], 1e-6f);
  }
  EXPECT_EQ(isolated.warnings, direct.warnings);
  EXPECT_EQ(isolated.unit_scale_factor, direct.unit_scale_factor);
}

TEST(AssimpIsolation, BytesThatAreNoSceneAreRefused) {
  const std::string bytes =
      encode_assimp_scene(import_assimp_in_process(testing::shared_data("skinned/other/assimp_fbx/huesitos.fbx")));
  EXPECT_NO_THROW(decode_assimp_scene(bytes, "h.fbx"));
  // Cut anywhere, or a count made huge: an InputError, never a read past the end or a huge allocation.
  for (std::size_t size = 0; size < bytes.size(); size += 1 + size / 7)
    EXPECT_THROW(decode_assimp_scene(std::string_view(bytes).substr(0, size), "h.fbx"), InputError) << size;
  std::string huge = bytes;
  for (int i = 4; i < 12; ++i) huge[static_cast<std::size_t>(i)] = '\xff';  // the joint count
  EXPECT_EQ(testing::input_error_of([&] { decode_assimp_scene(huge, "h.fbx"); }),
            "h.fbx: expected a scene from the assimp import, found bytes that are not one (a count of "
            "18446744073709551615 at byte 4, more than the bytes left hold)");
}

}  // namespace
}  // namespace marionette
