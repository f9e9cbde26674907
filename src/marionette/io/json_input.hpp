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

#include "marionette/io/text_cursor.hpp"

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

// A pull reader over JSON text for readers whose every error, of syntax or of content, names the line and
// column of the value at fault: "FILE:LINE:COL: expected X, found Y" (found as describe_json words it). The
// whole text is checked first (check_json_nesting, then nlohmann's validator, with parse_json_text's messages
// where it fails), so the reads below meet well-formed JSON only; no document is built, so a large results
// file costs its text and nothing more.
class JsonCursor {
 public:
  enum class Kind { null, boolean, number, string, array, object };

  JsonCursor(std::string_view text, std::string file);
  JsonCursor(const JsonCursor&) = delete;
  JsonCursor& operator=(const JsonCursor&) = delete;

  const std::string& file() const { return file_; }
  void restart() { pos_ = start_, after_open_ = false; }  // back to the first value
  // The next value's kind and where it starts (whitespace skipped).
  Kind peek();
  std::size_t offset();

  // '{': fails with `expected` at any other value. Then next_key gives each key (the cursor on its value)
  // until the closing '}', which it consumes and answers false to.
  void enter_object(std::string_view expected);
  bool next_key(std::string& key);
  // '[', then next_element: true with the cursor on the next element, false at the ']' it consumes.
  void enter_array(std::string_view expected);
  bool next_element();

  double number(std::string_view expected);  // finite; a number too small for a double reads as 0
  // The decimal read straight to the nearest float (a float written as its shortest decimal reads back
  // exactly); InputError beyond a float's range.
  float number_float(std::string_view expected);
  std::string string(std::string_view expected);  // unescaped, UTF-8
  bool null();                                    // consumes a null and says true; false for another value
  void skip();                                    // the next value, whatever it holds

  // "an array of 3", "the string \"x\"", "2.5 (number)", ...: the value at `offset`.
  std::string describe_at(std::size_t offset) const;
  [[noreturn]] void fail(std::string_view expected);  // at the next value, found what it is
  [[noreturn]] void fail_at(std::size_t offset, std::string_view expected, std::string_view found) const;

 private:
  void skip_space();
  void expect(char c, std::string_view expected);
  void enter(Kind kind, std::string_view expected);  // past '[' or '{'
  // Past `close` (false), or past the ',' before the next member unless it is the first (true).
  bool next_member(char close, std::string_view separator);
  std::string_view number_token(std::string_view expected);
  std::size_t end_of_value(std::size_t offset) const;

  std::string_view text_;
  std::string file_;
  TextCursor cursor_;      // for locations and messages
  std::size_t start_ = 0;  // past a UTF-8 byte order mark, which nlohmann allows too
  std::size_t pos_ = 0;
  bool after_open_ = false;  // just past '[' or '{': no ',' before the first element or key
};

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
