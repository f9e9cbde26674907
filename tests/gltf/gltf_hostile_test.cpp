// Hostile glTF and GLB files (issue 16), each built here in a temporary folder: nesting that would overflow the
// stack, accessors that ask for gigabytes, buffer URIs that lead out of the model's folder, values tinygltf
// drops without a word, and messages that must name the JSON path. Each must end in an InputError (exit 1 from
// the command line), bounded in time and memory.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "marionette/io/file.hpp"
#include "marionette/gltf/gltf_reader.hpp"
#include "marionette/io/input_error.hpp"
#include "support/program.hpp"
#include "support/input_error.hpp"

namespace marionette {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing::TempDir;

constexpr int kUnsignedByte = 5121, kFloat = 5126;

// What parse_gltf says about `text`, or "" (a test failure) where it reads it.
std::string error_of(std::string_view text, const std::string& name = "h.gltf", const fs::path& folder = "/nowhere") {
  return testing::input_error_of([&] { parse_gltf(text, name, folder); });
}

std::string read_error(const fs::path& path) {
  return testing::input_error_of([&] { read_gltf(path); });
}

json asset() { return {{"asset", {{"version", "2.0"}}}}; }

// One joint "root"; node 1 holds mesh 0 (one triangle, weighted to the root) with skin 0.
json skinned_triangle(const std::string& buffer_uri) {
  json doc = asset();
  doc["nodes"] = {{{"name", "root"}}, {{"name", "mesh"}, {"mesh", 0}, {"skin", 0}}};
  doc["skins"] = {{{"joints", {0}}}};
  doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"JOINTS_0", 1}, {"WEIGHTS_0", 2}}}}}}}};
  // 36 bytes of positions, 12 of joints, 48 of weights.
  doc["bufferViews"] = {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                        {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 12}},
                        {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 48}}};
  doc["accessors"] = {{{"bufferView", 0}, {"componentType", kFloat}, {"count", 3}, {"type", "VEC3"}},
                      {{"bufferView", 1}, {"componentType", kUnsignedByte}, {"count", 3}, {"type", "VEC4"}},
                      {{"bufferView", 2}, {"componentType", kFloat}, {"count", 3}, {"type", "VEC4"}}};
  doc["buffers"] = {{{"uri", buffer_uri}, {"byteLength", 96}}};
  return doc;
}

// The triangle's buffer; `weight1` is vertex 1's first weight.
std::string triangle_bin(float weight1 = 1.0f) {
  const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const float weights[12] = {1, 0, 0, 0, weight1, 0, 0, 0, 1, 0, 0, 0};
  std::string bin(reinterpret_cast<const char*>(positions), sizeof positions);
  bin.append(12, '\0');
  bin.append(reinterpret_cast<const char*>(weights), sizeof weights);
  return bin;
}

std::string nested(int levels) { return std::string(levels, '[') + std::string(levels, ']'); }

// ---- Nesting ----

TEST(GltfHostile, DeepNestingIsRefusedBeforeAnyParserRecursesIntoIt) {
  const std::string prefix = R"({"asset":{"version":"2.0"},"extras":)";
  // The object is level 1; the 512th '[' opens level 513.
  EXPECT_EQ(error_of(prefix + nested(100000) + "}"),
            fmt::format("h.gltf:1:{}: expected at most 512 levels of nesting, found more", prefix.size() + 512));
  EXPECT_NE(error_of(R"({"asset":{"version":"2.0"},"nodes":[{"extras":)" + nested(20000) + "}]}")
                .find("expected at most 512 levels of nesting, found more"),
            std::string::npos);
  // The draco rewrite parses and dumps the JSON too.
  EXPECT_NE(error_of(prefix + nested(20000) + R"(,"extensionsUsed":["KHR_draco_mesh_compression"]})")
                .find("levels of nesting"),
            std::string::npos);
}

TEST(GltfHostile, NestingUpToTheLimitAndBracketsInStringsAreRead) {
  EXPECT_NO_THROW(parse_gltf(R"({"asset":{"version":"2.0"},"extras":)" + nested(511) + "}", "h.gltf", "/nowhere"));
  const std::string brackets(100000, '[');
  EXPECT_NO_THROW(parse_gltf(R"({"asset":{"version":"2.0"},"extras":")" + brackets + R"(\"["})", "h.gltf", "/nowhere"));
}

TEST(GltfHostile, DeepNestingInTheJsonChunkOfAGlb) {
  std::string chunk = R"({"asset":{"version":"2.0"},"extras":)" + nested(20000) + "}";
  chunk.append((4 - chunk.size() % 4) % 4, ' ');
  const auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string glb = "glTF" + u32(2) + u32(static_cast<std::uint32_t>(20 + chunk.size())) +
                          u32(static_cast<std::uint32_t>(chunk.size())) + "JSON" + chunk;
  EXPECT_NE(error_of(glb, "h.glb").find("h.glb:1:"), std::string::npos);
}

// ---- Values tinygltf drops or coerces ----

TEST(GltfHostile, ValuesTinygltfWouldDropAreErrorsWithTheirPath) {
  const auto with = [](const json& extra) {
    json doc = asset();
    doc.update(extra);
    return error_of(doc.dump());
  };
  EXPECT_EQ(with({{"accessors", {{{"byteOffset", -4}, {"componentType", kFloat}, {"count", 1}, {"type", "VEC3"}}}}}),
            "h.gltf: accessors[0].byteOffset: expected a whole number from 0, found -4 (number)");
  EXPECT_EQ(with({{"bufferViews", {{{"buffer", 0}, {"byteLength", 4}, {"byteStride", -12}}}}}),
            "h.gltf: bufferViews[0].byteStride: expected a whole number from 0, found -12 (number)");
  EXPECT_EQ(with({{"nodes", {{{"translation", {"a", "b", "c"}}}}}}),
            "h.gltf: nodes[0].translation[0]: expected a number, found the string \"a\"");
  EXPECT_EQ(with({{"nodes", {{{"rotation", {0, 0, 0}}}}}}),
            "h.gltf: nodes[0].rotation: expected an array of 4 numbers, found an array of 3");
  EXPECT_EQ(
      with({{"nodes", {{{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}, {"translation", {1, 2, 3}}}}}}),
      "h.gltf: nodes[0]: expected either a matrix or translation, rotation and scale, found both");
  EXPECT_EQ(with({{"scene", -5}}), "h.gltf: scene: expected an index (a whole number from 0), found -5 (number)");
  EXPECT_EQ(with({{"scene", 0.5}}), "h.gltf: scene: expected an index (a whole number from 0), found 0.5 (number)");
  EXPECT_EQ(with({{"asset", {{"version", "3.0"}}}}),
            "h.gltf: asset.version: expected \"2.0\" (glTF 2), found the string \"3.0\"");
  EXPECT_EQ(with({{"nodes", {{"0", {{"name", "a"}}}}}, {"skins", {{{"joints", {0}}}}}}),
            "h.gltf: nodes: expected an array of objects, found an object");
  EXPECT_EQ(with({{"meshes",
                   {{{"primitives",
                      {{{"attributes", {{"POSITION", 0}}},
                        {"extensions", {{"KHR_draco_mesh_compression", json::array()}}}}}}}}}}),
            "h.gltf: meshes[0].primitives[0].extensions.KHR_draco_mesh_compression: expected an object, found an "
            "array of 0");
  EXPECT_EQ(with({{"nodes", {{{"mesh", "0"}}}}}),
            "h.gltf: nodes[0].mesh: expected an index (a whole number from 0), found the string \"0\"");
}

TEST(GltfHostile, AGlbOfFewerThanFourBytesFailsOnItsHeader) {
  for (const std::string bytes : {"", "g", "gl", "glT"})
    EXPECT_EQ(error_of(bytes, "tiny.glb"),
              fmt::format("tiny.glb: GLB header: expected at least 20 bytes, found {} bytes", bytes.size()));
  // JSON text named .glb is still read as JSON.
  EXPECT_NE(error_of("{}", "text.glb").find("(top): expected a field \"asset\""), std::string::npos);
}

// ---- Messages with the JSON path ----

TEST(GltfHostile, ANegativeWeightNamesItsAttributeAndVertex) {
  const TempDir dir;
  write_file_atomically(dir / "t.bin", triangle_bin(-5.0f));
  write_file_atomically(dir / "t.gltf", skinned_triangle("t.bin").dump());
  EXPECT_EQ(read_error(dir / "t.gltf"), (dir / "t.gltf").string() +
                                            ": meshes[0].primitives[0].attributes.WEIGHTS_0[1]: expected weights of at "
                                            "least 0, found -5 for its joint 0");
}

// ---- Buffer files ----

class GltfBufferFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_ / "model" / "sub");
    write_file_atomically(dir_ / "model" / "t.bin", triangle_bin());
    // A file outside the model's folder whose size would match: its bytes must never become vertices.
    write_file_atomically(dir_ / "secret.bin", std::string(96, 'S'));
  }

  // What reading model/t.gltf with buffer `uri` of `byte_length` bytes says.
  std::string error_for(const std::string& uri, int byte_length = 96) {
    json doc = skinned_triangle(uri);
    doc["buffers"][0]["byteLength"] = byte_length;
    write_file_atomically(model(), doc.dump());
    return read_error(model());
  }
  fs::path model() const { return dir_ / "model" / "t.gltf"; }
  std::string prefix() const { return model().string() + ": buffers[0].uri: expected "; }

  TempDir dir_;
};

TEST_F(GltfBufferFiles, AFileInsideTheFolderIsRead) {
  json doc = skinned_triangle("sub/../t.bin");
  write_file_atomically(model(), doc.dump());
  EXPECT_EQ(read_gltf(model()).meshes.at(0).positions.at(1).x(), 1.0f);
  fs::copy_file(dir_ / "model" / "t.bin", dir_ / "model" / "sub" / "my file.bin");
  write_file_atomically(model(), skinned_triangle("sub/my%20file.bin").dump());
  EXPECT_EQ(read_gltf(model()).meshes.size(), 1u);
}

TEST_F(GltfBufferFiles, PathsOutOfTheFolderAreRefusedWithoutOpeningThem) {
  // A FIFO there: opening it would block, so a test that returns shows it was never opened.
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  EXPECT_EQ(error_for("../secret.bin"), prefix() +
                                            "a path inside the model's folder, found the string "
                                            "\"../secret.bin\", which leaves it");
  EXPECT_EQ(error_for("..%2Ffifo"), prefix() +
                                        "a path inside the model's folder, found the string \"..%2Ffifo\", "
                                        "which leaves it");
  EXPECT_EQ(error_for("sub/../../fifo").find(prefix() + "a path inside the model's folder"), 0u);
  EXPECT_EQ(error_for((dir_ / "secret.bin").string()).find(prefix() + "a path relative to the model's folder"), 0u);
  EXPECT_EQ(error_for("%2Fetc%2Fpasswd").find(prefix() + "a path relative to the model's folder"), 0u);
  fs::create_symlink(dir_ / "secret.bin", dir_ / "model" / "link.bin");
  fs::create_directory_symlink(dir_.path(), dir_ / "model" / "up");
  EXPECT_EQ(error_for("link.bin"), prefix() +
                                       "a path inside the model's folder, found the string \"link.bin\", "
                                       "which leads out of it through a symbolic link");
  EXPECT_EQ(error_for("up/fifo").find(prefix() + "a path inside the model's folder"), 0u);
  // A wrong byteLength says nothing of the size of a file outside.
  EXPECT_EQ(error_for("../secret.bin", 12).find("96"), std::string::npos);
}

TEST_F(GltfBufferFiles, AMissingFileIsNotLookedUpInTheWorkingFolder) {
  const fs::path working = fs::current_path();
  fs::create_directory(dir_ / "cwd");
  write_file_atomically(dir_ / "cwd" / "elsewhere.bin", triangle_bin());
  ASSERT_EQ(::chdir((dir_ / "cwd").c_str()), 0);
  const std::string error = error_for("elsewhere.bin");
  ASSERT_EQ(::chdir(working.c_str()), 0);
  EXPECT_EQ(error, prefix() + "a file in the model's folder, found the string \"elsewhere.bin\", which is not there");
}

TEST_F(GltfBufferFiles, FoldersFifosAndWrongSizesAreRefusedBeforeReading) {
  ASSERT_EQ(::mkfifo((dir_ / "model" / "fifo").c_str(), 0600), 0);
  EXPECT_EQ(error_for("fifo"), prefix() + "a regular file, found the string \"fifo\", a FIFO");
  EXPECT_EQ(error_for("sub"), prefix() + "a regular file, found the string \"sub\", a folder");
  EXPECT_EQ(error_for("."), prefix() + "the name of a file in the model's folder, found the string \".\"");
  EXPECT_EQ(error_for("sub/"), prefix() + "the name of a file in the model's folder, found the string \"sub/\"");
  // Inside the folder the real size may be told.
  EXPECT_EQ(error_for("t.bin", 95), prefix() +
                                        "a file of byteLength 95 bytes, found the string \"t.bin\", a file of "
                                        "96 bytes");
  EXPECT_EQ(error_for("t.bin", 2000000000)
                .find(model().string() + ": buffers[0].byteLength: expected at most "
                                         "1073741824 bytes in all buffer files"),
            0u);
}

// ---- Memory ----

// Mesh 0 with `primitives` primitives, all with POSITION accessor 0: `count` zeros (no bufferView), on an
// unskinned node.
json shared_viewless_positions(int primitives, std::size_t count) {
  json doc = asset();
  doc["nodes"] = {{{"name", "mesh"}, {"mesh", 0}}};
  doc["meshes"] = {{{"primitives", json::array()}}};
  for (int p = 0; p < primitives; ++p) doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", 0}}}});
  doc["accessors"] = {{{"componentType", kFloat}, {"count", count}, {"type", "VEC3"}}};
  return doc;
}

TEST(GltfHostileMemory, AViewlessAccessorCannotAskForMoreThanTheLimit) {
  const std::string error = error_of(shared_viewless_positions(1, std::size_t{1} << 24).dump());
  EXPECT_EQ(error.find("h.gltf: meshes[0].primitives[0].attributes.POSITION (accessors[0]): expected at most "), 0u)
      << error;
  EXPECT_NE(error.find("bytes of decoded data in all (the limit for"), std::string::npos) << error;
  EXPECT_NE(error.find("found 16777216 elements, 402653184 bytes more after 0"), std::string::npos) << error;
}

TEST(GltfHostileMemory, EveryUseOfASharedAccessorCounts) {
  // 786432 vertices (18 MiB of doubles) fit once; the fourth use passes 64 MiB.
  const std::string error = error_of(shared_viewless_positions(8, 3 << 18).dump());
  EXPECT_EQ(error.find("h.gltf: meshes[0].primitives[3].attributes.POSITION (accessors[0]): expected at most"), 0u)
      << error;
}

TEST(GltfHostileMemory, ViewlessInverseBindMatricesAndSharedSamplersAreBounded) {
  json doc = asset();
  doc["nodes"] = {{{"name", "root"}}, {{"name", "mesh"}, {"mesh", 0}, {"skin", 0}}};
  doc["skins"] = {{{"joints", {0}}, {"inverseBindMatrices", 0}}};
  doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", 1}}}}}}}};
  doc["accessors"] = {{{"componentType", kFloat}, {"count", 1 << 24}, {"type", "MAT4"}},
                      {{"componentType", kFloat}, {"count", 3}, {"type", "VEC3"}}};
  EXPECT_EQ(error_of(doc.dump()).find("h.gltf: skins[0].inverseBindMatrices (accessors[0]): expected at most"), 0u);

  json anim = asset();
  anim["nodes"] = {{{"name", "root"}}};
  anim["accessors"] = {{{"componentType", kFloat}, {"count", 1 << 20}, {"type", "SCALAR"}},
                       {{"componentType", kFloat}, {"count", 1 << 20}, {"type", "VEC3"}}};
  anim["animations"] = {{{"samplers", {{{"input", 0}, {"output", 1}}}}, {"channels", json::array()}}};
  for (int c = 0; c < 20; ++c)
    anim["animations"][0]["channels"].push_back({{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}});
  EXPECT_NE(error_of(anim.dump()).find("bytes of decoded data in all"), std::string::npos);
}

TEST(GltfHostileMemory, EmptyAnimationsAndMeshesOnManyJointsAreBounded) {
  // Each animation holds tracks for every joint, each mesh an inverse bind matrix per joint: 2000 joints
  // times 1000 animations of 2 bytes each would be 300 MB.
  json doc = asset();
  doc["nodes"] = json::array();
  for (int n = 0; n < 2000; ++n) doc["nodes"].push_back({{"name", fmt::format("j{}", n)}});
  doc["animations"] = json::array();
  for (int a = 0; a < 1000; ++a) doc["animations"].push_back(json::object());
  const std::string error = error_of(doc.dump());
  EXPECT_NE(error.find(": expected at most"), std::string::npos) << error;
  EXPECT_NE(error.find("found tracks for 2000 joints"), std::string::npos) << error;

  json meshes = shared_viewless_positions(1, 3);
  for (int n = 0; n < 2000; ++n) meshes["nodes"].push_back({{"name", fmt::format("j{}", n)}});
  for (int m = 0; m < 1000; ++m) meshes["nodes"].push_back({{"mesh", 0}});
  EXPECT_NE(error_of(meshes.dump()).find("inverse bind matrices"), std::string::npos);
}

TEST(GltfHostileMemory, AccessorsSharedWithinTheLimitAreReadOnceAndAlike) {
  const GltfFile file = parse_gltf(shared_viewless_positions(2, 3).dump(), "h.gltf", "/nowhere");
  ASSERT_EQ(file.meshes.size(), 2u);
  EXPECT_EQ(file.meshes[0].positions, file.meshes[1].positions);
}

// ---- The command line ----

bool sanitized() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
  return __has_feature(address_sanitizer);
#else
  return false;
#endif
}

TEST(GltfHostileCli, HostileFilesExitWith1InBoundedMemory) {
  if (testing::marionette_bin().empty()) GTEST_SKIP() << "MARIONETTE_BIN is not set";
  const TempDir dir;
  write_file_atomically(dir / "deep.gltf", R"({"asset":{"version":"2.0"},"extras":)" + nested(100000) + "}");
  write_file_atomically(dir / "big.gltf", shared_viewless_positions(8, std::size_t{1} << 24).dump());
  write_file_atomically(dir / "dot.gltf", skinned_triangle(".").dump());
  write_file_atomically(dir / "empty.glb", "");
  for (const char* name : {"deep.gltf", "big.gltf", "dot.gltf", "empty.glb"}) {
    // ASan reserves terabytes of address space: the memory limit applies to plain builds only.
    std::vector<std::string> args = {testing::marionette_bin(), "info", (dir / name).string()};
    if (!sanitized()) args.insert(args.begin(), {"prlimit", "--as=1000000000"});
    const testing::Result r = testing::run(args, {}, {.timeout_s = 60});
    EXPECT_EQ(r.code, 1) << name << ": " << r.err;
    EXPECT_NE(r.err.find((dir / name).string() + ":"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace marionette
