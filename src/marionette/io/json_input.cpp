#include "marionette/io/json_input.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "marionette/io/input_error.hpp"
#include "marionette/io/text_cursor.hpp"

namespace marionette {
namespace {

using json = nlohmann::json;

// nlohmann reports the byte just after the token it stopped at; the message gives the line and column where
// that token starts.
[[noreturn]] void fail_syntax(std::string_view text, const std::string& file, const json::parse_error& e) {
  const std::size_t last = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
  std::size_t first = last;
  std::string found = "the end of the file";
  if (last < text.size()) {
    const auto is_literal = [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+';
    };
    if (text[last] == '"' && last > 0) {
      first = text.rfind('"', last - 1);
      if (first == std::string_view::npos) first = last;
    } else if (is_literal(text[last])) {
      while (first > 0 && is_literal(text[first - 1])) --first;
    }
    std::string token(text.substr(first, std::min<std::size_t>(last - first + 1, 24)));
    for (char& c : token)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    found = token.front() == '"' ? fmt::format("the string {}", token) : fmt::format("\"{}\"", token);
  }
  // nlohmann's own reason, after its "parse error at line L, column C: " prefix.
  std::string reason = e.what();
  if (const std::size_t at = reason.find("syntax error"); at != std::string::npos) reason = reason.substr(at);
  const TextCursor cursor(text, file);
  cursor.fail(cursor.location_at(first), "JSON", fmt::format("{} ({})", found, reason));
}

// The offset of the first number literal outside strings that reads `token`: nlohmann names the number that
// overflows a double, not where it is, and parsing stopped at the first such one.
std::size_t find_number_literal(std::string_view text, std::string_view token) {
  const auto in_number = [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E';
  };
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] == '"') {  // past the string, its escapes included
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
      ++i;
    } else if (in_number(text[i])) {
      std::size_t end = i;
      while (end < text.size() && in_number(text[end])) ++end;
      if (text.substr(i, end - i) == token) return i;
      i = end;
    } else {
      ++i;
    }
  }
  return text.size();
}

// 1e999 or a 400-digit integer: JSON has no bound on numbers, a double does.
[[noreturn]] void fail_out_of_range(std::string_view text, const std::string& file, const json::out_of_range& e) {
  const std::string message = e.what();
  const std::size_t open = message.find('\'');
  const std::size_t close = message.rfind('\'');
  const std::string token = open < close ? message.substr(open + 1, close - open - 1) : std::string();
  const TextCursor cursor(text, file);
  const std::string shown = token.size() > 24 ? token.substr(0, 21) + "..." : token;
  cursor.fail(cursor.location_at(find_number_literal(text, token)), "a number in the range of a double",
              fmt::format("\"{}\"", shown));
}

// What a UTF-8 lead byte starts: the sequence's length (0: none) and the range of its second byte; later
// bytes are 0x80..0xBF (RFC 3629).
struct Utf8Lead {
  std::size_t length;
  unsigned char low, high;
};
Utf8Lead utf8_lead(unsigned char b) {
  if (b < 0x80) return {1, 0, 0};
  if (b >= 0xC2 && b <= 0xDF) return {2, 0x80, 0xBF};
  if (b == 0xE0) return {3, 0xA0, 0xBF};  // no overlong forms
  if (b == 0xED) return {3, 0x80, 0x9F};  // no surrogates
  if (b >= 0xE1 && b <= 0xEF) return {3, 0x80, 0xBF};
  if (b == 0xF0) return {4, 0x90, 0xBF};  // no overlong forms
  if (b >= 0xF1 && b <= 0xF3) return {4, 0x80, 0xBF};
  if (b == 0xF4) return {4, 0x80, 0x8F};  // nothing past U+10FFFF
  return {0, 0, 0};
}

// The length of the well-formed UTF-8 sequence that starts text[at], or 0 where none does.
std::size_t utf8_sequence_length(std::string_view text, std::size_t at) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const Utf8Lead lead = utf8_lead(byte(at));
  if (lead.length <= 1) return lead.length;
  if (at + lead.length > text.size() || byte(at + 1) < lead.low || byte(at + 1) > lead.high) return 0;
  for (std::size_t i = at + 2; i < at + lead.length; ++i)
    if (byte(i) < 0x80 || byte(i) > 0xBF) return 0;
  return lead.length;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

void check_json_nesting(std::string_view text, const std::string& file) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;  // the escaped character, a quote perhaps
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonNesting) {
        const TextCursor cursor(text, file);
        cursor.fail(cursor.location_at(i), fmt::format("at most {} levels of nesting", kMaxJsonNesting), "more");
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

std::string escape_bytes(std::string_view bytes) {
  std::string out;
  out.reserve(bytes.size());
  for (std::size_t i = 0; i < bytes.size();) {
    if (bytes[i] == '\\') {
      out += "\\\\";
      ++i;
    } else if (const std::size_t n = utf8_sequence_length(bytes, i); n > 0) {
      out += bytes.substr(i, n);
      i += n;
    } else {
      out += fmt::format("\\x{:02X}", static_cast<unsigned char>(bytes[i]));
      ++i;
    }
  }
  return out;
}

std::optional<std::string> unescape_bytes(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\\') {
      out += text[i];
    } else if (i + 1 < text.size() && text[i + 1] == '\\') {
      out += '\\';
      ++i;
    } else if (i + 3 < text.size() && text[i + 1] == 'x' && hex_digit(text[i + 2]) >= 0 &&
               hex_digit(text[i + 3]) >= 0) {
      out += static_cast<char>(hex_digit(text[i + 2]) * 16 + hex_digit(text[i + 3]));
      i += 3;
    } else {
      return std::nullopt;
    }
  }
  return out;
}

json parse_json_text(std::string_view text, const std::string& file) {
  check_json_nesting(text, file);
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    fail_syntax(text, file, e);
  } catch (const json::out_of_range& e) {  // "number overflow parsing '1e999'"
    fail_out_of_range(text, file, e);
  }
}

std::string describe_json(const json& value) {
  std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  switch (value.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return fmt::format("an array of {}", value.size());
    case json::value_t::string: return fmt::format("the string {}", text);
    case json::value_t::boolean: return text;
    default: return fmt::format("{} ({})", text, value.type_name());
  }
}

void JsonReader::fail(const std::string& path, std::string_view expected, std::string_view found) const {
  throw InputError(fmt::format("{}: {}: expected {}, found {}", file_, path, expected, found));
}

const json& JsonReader::field(const json& object, const std::string& path, const char* name) const {
  const auto it = object.find(name);
  if (it == object.end()) fail(path, fmt::format("a field \"{}\"", name), "none");
  return *it;
}

double JsonReader::number(const json& value, const std::string& path) const {
  if (!value.is_number()) fail(path, "a number", describe_json(value));
  const double v = value.get<double>();
  if (!std::isfinite(v)) fail(path, "a finite number", describe_json(value));
  return v;
}

bool JsonReader::boolean(const json& object, const std::string& path, const char* name, bool fallback) const {
  const auto it = object.find(name);
  if (it == object.end()) return fallback;
  if (!it->is_boolean()) fail(path + "." + name, "true or false", describe_json(*it));
  return it->get<bool>();
}

const std::string& JsonReader::string(const json& value, const std::string& path) const {
  if (!value.is_string()) fail(path, "a string", describe_json(value));
  return value.get_ref<const std::string&>();
}

}  // namespace marionette
