#pragma once
// A glTF file's JSON as the file has it, checked before tinygltf reads it: tinygltf 2.7 drops or coerces some
// bad values without a word (a byteOffset of -4 reads as 0, a translation of strings is left out, a matrix
// beside TRS wins), and it opens whatever file a buffer's URI names. Messages are "FILE: PATH: expected X,
// found Y", PATH a JSON path.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "marionette/gltf/gltf_tinygltf.hpp"

namespace marionette::gltf {

// Throws InputError for what tinygltf would let through: top-level lists that are not arrays of objects,
// indices and byte counts that are not whole numbers from 0, node transforms that are not arrays of numbers
// (or a matrix together with TRS), a scene that is no index, asset.version other than 2.x, and a
// KHR_draco_mesh_compression extension that is no object.
void check_document(const nlohmann::json& doc, const std::string& file);

// The files external buffers name, each checked before anything of it is read. A buffer's URI (after
// percent-decoding, as tinygltf decodes it) must be a relative path that stays inside the model's folder,
// symbolic links followed, and name a regular file of exactly its byteLength. data: URIs are tinygltf's.
class BufferFiles {
 public:
  // Throws InputError naming buffers[i].uri; says nothing of files outside `folder`, which it never opens.
  BufferFiles(const nlohmann::json& doc, const std::filesystem::path& folder, const std::string& file);
  BufferFiles(const BufferFiles&) = delete;
  BufferFiles& operator=(const BufferFiles&) = delete;

  // The folder to give tinygltf as its base: canonical, so that its joined paths are the ones checked.
  const std::string& base() const { return base_; }
  // tinygltf's file callbacks: only the checked files exist (no lookup in the current folder, no images),
  // and each is read as the checked file of its checked size. They point at this object.
  tinygltf::FsCallbacks callbacks();

 private:
  struct Checked {
    std::filesystem::path target;  // canonical
    std::uint64_t size;
  };
  static bool exists(const std::string& path, void* self);
  static bool read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* self);

  std::string base_;
  std::map<std::string, Checked> files_;  // by the path tinygltf asks for: base_ + "/" + decoded URI
};

}  // namespace marionette::gltf
