#include "marionette/gltf/gltf_document.hpp"

#include <algorithm>
#include <limits>
#include <string_view>

#include <fmt/format.h>

#include "marionette/io/file.hpp"
#include "marionette/io/input_error.hpp"
#include "marionette/io/json_input.hpp"

namespace marionette::gltf {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// The most bytes all external buffer files of a model may hold together, as read_file allows the model.
constexpr std::uint64_t kMaxBufferFileBytes = std::uint64_t{1} << 30;

constexpr std::string_view kDraco = "KHR_draco_mesh_compression";

std::string member(const std::string& path, std::string_view name) {
  return path.empty() ? std::string(name) : fmt::format("{}.{}", path, name);
}

// The checks of one document; every value is looked at where it is, so messages give its path.
class Checker {
 public:
  explicit Checker(const std::string& file) : r_(file) {}
  const JsonReader& reader() const { return r_; }

  // object[name], an array of objects, where present.
  const json* objects(const json& object, const std::string& path, std::string_view name) const {
    const json* list = find(object, name);
    if (list == nullptr) return nullptr;
    if (!list->is_array()) r_.fail(member(path, name), "an array of objects", describe_json(*list));
    for (std::size_t i = 0; i < list->size(); ++i)
      if (!(*list)[i].is_object())
        r_.fail(fmt::format("{}[{}]", member(path, name), i), "an object", describe_json((*list)[i]));
    return list;
  }

  // object[name], an object, where present.
  const json* object(const json& parent, const std::string& path, std::string_view name) const {
    const json* value = find(parent, name);
    if (value != nullptr && !value->is_object()) r_.fail(member(path, name), "an object", describe_json(*value));
    return value;
  }

  // An index into one of the document's lists (tinygltf reads it as an int), where present.
  void index(const json& object, const std::string& path, std::string_view name) const {
    if (const json* value = find(object, name)) check_index(*value, member(path, name));
  }

  void indices(const json& object, const std::string& path, std::string_view name) const {
    const json* list = find(object, name);
    if (list == nullptr) return;
    if (!list->is_array()) r_.fail(member(path, name), "an array of indices", describe_json(*list));
    for (std::size_t k = 0; k < list->size(); ++k)
      check_index((*list)[k], fmt::format("{}[{}]", member(path, name), k));
  }

  // A count of bytes or elements, where present (tinygltf reads -4 as 0).
  void count(const json& object, const std::string& path, std::string_view name) const {
    const json* value = find(object, name);
    if (value != nullptr && !value->is_number_unsigned())
      r_.fail(member(path, name), "a whole number from 0", describe_json(*value));
  }

  void string(const json& object, const std::string& path, std::string_view name) const {
    if (const json* value = find(object, name)) r_.string(*value, member(path, name));
  }

  // An array of N finite numbers, where present (tinygltf leaves out one that holds anything else).
  template <int N>
  bool numbers(const json& object, const std::string& path, std::string_view name) const {
    const json* value = find(object, name);
    if (value != nullptr) r_.numbers<N>(*value, member(path, name));
    return value != nullptr;
  }

 private:
  static const json* find(const json& object, std::string_view name) {
    const auto it = object.find(name);
    return it == object.end() ? nullptr : &*it;
  }

  void check_index(const json& value, const std::string& path) const {
    if (!value.is_number_unsigned() || value.get<std::uint64_t>() > std::numeric_limits<int>::max())
      r_.fail(path, "an index (a whole number from 0)", describe_json(value));
  }

  JsonReader r_;
};

void check_asset(const Checker& c, const json& doc) {
  const JsonReader& r = c.reader();
  const json& asset = r.field(doc, "(top)", "asset");
  if (!asset.is_object()) r.fail("asset", "an object", describe_json(asset));
  const json& version = r.field(asset, "asset", "version");
  // "2.0", or a later 2.x, which a 2.0 reader may read (glTF 2.0, 3.2).
  const auto is_version_2 = [](const std::string& v) {
    return v.size() > 2 && v.compare(0, 2, "2.") == 0 &&
           std::all_of(v.begin() + 2, v.end(), [](char d) { return d >= '0' && d <= '9'; });
  };
  if (!version.is_string() || !is_version_2(version.get<std::string>()))
    r.fail("asset.version", "\"2.0\" (glTF 2)", describe_json(version));
}

void check_nodes(const Checker& c, const json& doc) {
  const json* nodes = c.objects(doc, "", "nodes");
  if (nodes == nullptr) return;
  for (std::size_t n = 0; n < nodes->size(); ++n) {
    const json& node = (*nodes)[n];
    const std::string path = fmt::format("nodes[{}]", n);
    for (const char* name : {"mesh", "skin", "camera"}) c.index(node, path, name);
    c.indices(node, path, "children");
    const bool translation = c.numbers<3>(node, path, "translation");
    const bool rotation = c.numbers<4>(node, path, "rotation");
    const bool scale = c.numbers<3>(node, path, "scale");
    if (c.numbers<16>(node, path, "matrix") && (translation || rotation || scale))
      c.reader().fail(path, "either a matrix or translation, rotation and scale", "both");
  }
}

void check_meshes(const Checker& c, const json& doc) {
  const json* meshes = c.objects(doc, "", "meshes");
  if (meshes == nullptr) return;
  for (std::size_t m = 0; m < meshes->size(); ++m) {
    const std::string mesh_path = fmt::format("meshes[{}]", m);
    const json* primitives = c.objects((*meshes)[m], mesh_path, "primitives");
    if (primitives == nullptr) continue;
    for (std::size_t p = 0; p < primitives->size(); ++p) {
      const json& primitive = (*primitives)[p];
      const std::string path = fmt::format("{}.primitives[{}]", mesh_path, p);
      if (const json* attributes = c.object(primitive, path, "attributes"))
        for (const auto& [name, value] : attributes->items()) c.index(*attributes, path + ".attributes", name);
      c.index(primitive, path, "indices");
      c.index(primitive, path, "material");
      c.count(primitive, path, "mode");
      c.objects(primitive, path, "targets");
      const json* extensions = c.object(primitive, path, "extensions");
      if (extensions == nullptr) continue;
      if (const json* draco = c.object(*extensions, path + ".extensions", kDraco))
        c.index(*draco, member(path + ".extensions", kDraco), "bufferView");
    }
  }
}

void check_data(const Checker& c, const json& doc) {
  if (const json* accessors = c.objects(doc, "", "accessors"))
    for (std::size_t a = 0; a < accessors->size(); ++a) {
      const json& accessor = (*accessors)[a];
      const std::string path = fmt::format("accessors[{}]", a);
      c.index(accessor, path, "bufferView");
      c.count(accessor, path, "byteOffset");
      c.count(accessor, path, "count");
      const json* sparse = c.object(accessor, path, "sparse");
      if (sparse == nullptr) continue;
      c.count(*sparse, path + ".sparse", "count");
      for (const char* part : {"indices", "values"})
        if (const json* p = c.object(*sparse, path + ".sparse", part)) {
          c.index(*p, member(path + ".sparse", part), "bufferView");
          c.count(*p, member(path + ".sparse", part), "byteOffset");
        }
    }
  if (const json* views = c.objects(doc, "", "bufferViews"))
    for (std::size_t v = 0; v < views->size(); ++v) {
      const std::string path = fmt::format("bufferViews[{}]", v);
      c.index((*views)[v], path, "buffer");
      for (const char* name : {"byteOffset", "byteLength", "byteStride"}) c.count((*views)[v], path, name);
    }
  if (const json* buffers = c.objects(doc, "", "buffers"))
    for (std::size_t b = 0; b < buffers->size(); ++b) {
      c.count((*buffers)[b], fmt::format("buffers[{}]", b), "byteLength");
      c.string((*buffers)[b], fmt::format("buffers[{}]", b), "uri");
    }
}

void check_skins_and_animations(const Checker& c, const json& doc) {
  if (const json* scenes = c.objects(doc, "", "scenes"))
    for (std::size_t s = 0; s < scenes->size(); ++s) c.indices((*scenes)[s], fmt::format("scenes[{}]", s), "nodes");
  if (const json* skins = c.objects(doc, "", "skins"))
    for (std::size_t s = 0; s < skins->size(); ++s) {
      const std::string path = fmt::format("skins[{}]", s);
      c.indices((*skins)[s], path, "joints");
      c.index((*skins)[s], path, "inverseBindMatrices");
      c.index((*skins)[s], path, "skeleton");
    }
  const json* animations = c.objects(doc, "", "animations");
  if (animations == nullptr) return;
  for (std::size_t a = 0; a < animations->size(); ++a) {
    const std::string path = fmt::format("animations[{}]", a);
    if (const json* channels = c.objects((*animations)[a], path, "channels"))
      for (std::size_t k = 0; k < channels->size(); ++k) {
        const std::string channel = fmt::format("{}.channels[{}]", path, k);
        c.index((*channels)[k], channel, "sampler");
        if (const json* target = c.object((*channels)[k], channel, "target"))
          c.index(*target, channel + ".target", "node");
      }
    if (const json* samplers = c.objects((*animations)[a], path, "samplers"))
      for (std::size_t k = 0; k < samplers->size(); ++k) {
        const std::string sampler = fmt::format("{}.samplers[{}]", path, k);
        c.index((*samplers)[k], sampler, "input");
        c.index((*samplers)[k], sampler, "output");
      }
  }
}

// As tinygltf decodes a URI (its dlib::urldecode): %XX and '+' as a space.
std::string percent_decoded(std::string_view uri) {
  const auto hex = [](char h) -> int {
    if (h >= '0' && h <= '9') return h - '0';
    if (h >= 'a' && h <= 'f') return h - 'a' + 10;
    if (h >= 'A' && h <= 'F') return h - 'A' + 10;
    return 0;
  };
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      out += ' ';
    } else if (uri[i] == '%' && i + 2 < uri.size()) {
      out += static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

bool is_inside(const fs::path& path, const fs::path& folder) {
  return std::mismatch(folder.begin(), folder.end(), path.begin(), path.end()).first == folder.end();
}

std::string kind_of(const fs::file_status& status) {
  switch (status.type()) {
    case fs::file_type::directory: return "a folder";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::character:
    case fs::file_type::block: return "a device";
    case fs::file_type::socket: return "a socket";
    default: return "another kind of file";
  }
}

}  // namespace

void check_document(const json& doc, const std::string& file) {
  const Checker c(file);
  if (!doc.is_object()) c.reader().fail("(top)", "a glTF object", describe_json(doc));
  check_asset(c, doc);
  c.index(doc, "", "scene");
  for (const char* list : {"cameras", "images", "materials", "samplers", "textures"}) c.objects(doc, "", list);
  check_nodes(c, doc);
  check_meshes(c, doc);
  check_data(c, doc);
  check_skins_and_animations(c, doc);
}

BufferFiles::BufferFiles(const json& doc, const fs::path& folder, const std::string& file) {
  std::error_code error;
  const fs::path absolute = fs::absolute(folder.empty() ? fs::path(".") : folder);
  fs::path base = fs::weakly_canonical(absolute, error);
  if (error) base = absolute.lexically_normal();
  base_ = base.string();
  const auto buffers = doc.find("buffers");
  if (buffers == doc.end() || !buffers->is_array()) return;
  const JsonReader r(file);
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < buffers->size(); ++i) {
    const json& buffer = (*buffers)[i];
    const auto uri = buffer.find("uri");
    const auto length = buffer.find("byteLength");
    // Other types are check_document's to report, a missing byteLength tinygltf's.
    if (uri == buffer.end() || !uri->is_string() || length == buffer.end() || !length->is_number_unsigned()) continue;
    const std::string& text = uri->get_ref<const std::string&>();
    if (tinygltf::IsDataURI(text)) continue;
    const std::string path = fmt::format("buffers[{}].uri", i);
    const std::string given = describe_json(*uri);
    const std::uint64_t byte_length = length->get<std::uint64_t>();
    if (byte_length > kMaxBufferFileBytes - total)
      r.fail(fmt::format("buffers[{}].byteLength", i),
             fmt::format("at most {} bytes in all buffer files (the limit for a model's buffers)", kMaxBufferFileBytes),
             fmt::format("{} more after {}", byte_length, total));
    total += byte_length;

    const std::string decoded = percent_decoded(text);
    const fs::path relative = fs::path(decoded).lexically_normal();
    if (relative.has_root_path()) r.fail(path, "a path relative to the model's folder", given + ", an absolute one");
    if (!relative.empty() && *relative.begin() == "..")
      r.fail(path, "a path inside the model's folder", given + ", which leaves it");
    if (decoded.find('\0') != std::string::npos || relative.filename().empty() || relative.filename() == ".")
      r.fail(path, "the name of a file in the model's folder", given);
    const fs::path target = fs::weakly_canonical(base / relative, error);
    if (error || !is_inside(target, base))
      r.fail(path, "a path inside the model's folder", given + ", which leads out of it through a symbolic link");
    const fs::file_status status = fs::status(target, error);
    if (!fs::exists(status)) r.fail(path, "a file in the model's folder", given + ", which is not there");
    if (!fs::is_regular_file(status)) r.fail(path, "a regular file", fmt::format("{}, {}", given, kind_of(status)));
    const std::uint64_t size = fs::file_size(target, error);
    if (error || size != byte_length)
      r.fail(path, fmt::format("a file of byteLength {} bytes", byte_length),
             fmt::format("{}, a file of {} bytes", given, size));
    // The path tinygltf asks for: the decoded URI joined to the base as its JoinPath does.
    files_[base_.back() == '/' ? base_ + decoded : base_ + "/" + decoded] = {target, size};
  }
}

tinygltf::FsCallbacks BufferFiles::callbacks() {
  return {&BufferFiles::exists, &tinygltf::ExpandFilePath, &BufferFiles::read, nullptr, this};
}

bool BufferFiles::exists(const std::string& path, void* self) {
  return static_cast<const BufferFiles*>(self)->files_.count(path) != 0;
}

bool BufferFiles::read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* self) {
  const auto& files = static_cast<const BufferFiles*>(self)->files_;
  const auto it = files.find(path);
  if (it == files.end()) return false;
  try {
    *out = read_regular_file(it->second.target, it->second.size);
    return true;
  } catch (const InputError& e) {
    if (err != nullptr) *err += e.what();
    return false;
  }
}

}  // namespace marionette::gltf
