#pragma once
// JSON files (animation projects, joint limits) read with the messages every reader here gives: text that
// does not parse is "FILE:LINE:COL: expected JSON, found X (reason)", and a field that is missing or wrong is
// "FILE: PATH: expected X, found Y", PATH a JSON path such as keys[2].time.
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace marionette {

// The deepest nesting of arrays and objects any JSON reader here accepts. nlohmann parses without recursion,
// but dump(), copies and tinygltf's conversion of extras recurse once per level; real files nest about ten.
inline constexpr int kMaxJsonNesting = 512;

// Throws InputError "FILE:LINE:COL: expected at most 512 levels of nesting, found more" at the bracket that
// opens level 513. One linear pass that skips strings (escapes included); whether the brackets match is the
// parser's to say. Every JSON text is checked before it is parsed.
void check_json_nesting(std::string_view text, const std::string& file);

// Throws InputError with the line and column of the token where parsing stopped (check_json_nesting first).
nlohmann::json parse_json_text(std::string_view text, const std::string& file);

// What a JSON value is, for "found ..." in messages ("the string \"x\"", "an array of 2", "3 (number)").
std::string describe_json(const nlohmann::json& value);

// Any bytes as UTF-8 text a JSON string can hold, losslessly: each byte that is not part of a UTF-8 sequence
// becomes the four characters \xNN (upper-case hex) and each backslash \\; the rest stays as it is. Text that
// is UTF-8 without a backslash (every name in practice) comes out unchanged.
std::string escape_bytes(std::string_view bytes);
// The bytes escape_bytes was given; nullopt for text it cannot have made (a backslash not followed by \ or xNN).
std::optional<std::string> unescape_bytes(std::string_view text);

// Reads a document's fields; every error names the file and the JSON path.
class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& path, std::string_view expected, std::string_view found) const;

  const nlohmann::json& field(const nlohmann::json& object, const std::string& path, const char* name) const;
  double number(const nlohmann::json& value, const std::string& path) const;  // finite
  // The field `name` of `object`, or `fallback` where it is absent.
  bool boolean(const nlohmann::json& object, const std::string& path, const char* name, bool fallback) const;
  const std::string& string(const nlohmann::json& value, const std::string& path) const;

  template <int N>
  Eigen::Matrix<double, N, 1> numbers(const nlohmann::json& value, const std::string& path) const {
    if (!value.is_array() || value.size() != N)
      fail(path, fmt::format("an array of {} numbers", N), describe_json(value));
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) out[i] = number(value[static_cast<std::size_t>(i)], fmt::format("{}[{}]", path, i));
    return out;
  }

 private:
  std::string file_;
};

}  // namespace marionette
