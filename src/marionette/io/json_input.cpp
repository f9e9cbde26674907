#include "marionette/io/json_input.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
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

namespace marionette {
namespace {

bool is_json_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool in_number_token(char c) {
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
}
// The offset just past the string whose opening quote is at `offset`.
std::size_t end_of_string(std::string_view text, std::size_t offset) {
  std::size_t i = offset + 1;
  while (i < text.size() && text[i] != '"') i += text[i] == '\\' ? 2 : 1;
  return std::min(i + 1, text.size());
}
// A number below the smallest subnormal ("1e-400") is out of range for from_chars; JSON's value is 0.
bool is_underflow(std::string_view token) {
  const std::size_t e = token.find_first_of("eE");
  return e != std::string_view::npos && e + 1 < token.size() && token[e + 1] == '-';
}
template <class T>
T signed_zero(std::string_view token) {
  return token.front() == '-' ? -T(0) : T(0);
}

}  // namespace

JsonCursor::JsonCursor(std::string_view text, std::string file)
    : text_(text), file_(std::move(file)), cursor_(text, file_) {
  check_json_nesting(text_, file_);
  if (!json::accept(text_.begin(), text_.end())) parse_json_text(text_, file_);  // throws with the position
  if (text_.starts_with("\xEF\xBB\xBF")) start_ = pos_ = 3;
}

void JsonCursor::skip_space() {
  while (pos_ < text_.size() && is_json_space(text_[pos_])) ++pos_;
}

std::size_t JsonCursor::offset() {
  skip_space();
  return pos_;
}

JsonCursor::Kind JsonCursor::peek() {
  skip_space();
  switch (pos_ < text_.size() ? text_[pos_] : '\0') {
    case '{': return Kind::object;
    case '[': return Kind::array;
    case '"': return Kind::string;
    case 't':
    case 'f': return Kind::boolean;
    case 'n': return Kind::null;
    default: return Kind::number;
  }
}

void JsonCursor::expect(char c, std::string_view expected) {
  skip_space();
  if (pos_ >= text_.size() || text_[pos_] != c) fail(expected);
  ++pos_;
}

void JsonCursor::enter(Kind kind, std::string_view expected) {
  if (peek() != kind) fail(expected);
  ++pos_;
  after_open_ = true;
}

bool JsonCursor::next_member(char close, std::string_view separator) {
  skip_space();
  const bool first = after_open_;
  after_open_ = false;
  if (pos_ < text_.size() && text_[pos_] == close) {
    ++pos_;
    return false;
  }
  if (!first) expect(',', separator);
  return true;
}

void JsonCursor::enter_object(std::string_view expected) { enter(Kind::object, expected); }

bool JsonCursor::next_key(std::string& key) {
  if (!next_member('}', "',' or '}'")) return false;
  key = string("a key");
  expect(':', "':'");
  return true;
}

void JsonCursor::enter_array(std::string_view expected) { enter(Kind::array, expected); }

bool JsonCursor::next_element() { return next_member(']', "',' or ']'"); }

std::string_view JsonCursor::number_token(std::string_view expected) {
  skip_space();
  if (pos_ >= text_.size() || !(text_[pos_] == '-' || (text_[pos_] >= '0' && text_[pos_] <= '9'))) fail(expected);
  std::size_t end = pos_;
  while (end < text_.size() && in_number_token(text_[end])) ++end;
  return text_.substr(pos_, end - pos_);
}

double JsonCursor::number(std::string_view expected) {
  const std::string_view token = number_token(expected);
  double value = 0;
  const auto [stop, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec == std::errc::result_out_of_range && is_underflow(token))
    value = signed_zero<double>(token);
  else if (ec != std::errc() || stop != token.data() + token.size() || !std::isfinite(value))
    fail_at(pos_, "a number in the range of a double", describe_at(pos_));
  pos_ += token.size();
  return value;
}

float JsonCursor::number_float(std::string_view expected) {
  const std::string_view token = number_token(expected);
  float value = 0;
  const auto [stop, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec == std::errc::result_out_of_range && is_underflow(token))
    value = signed_zero<float>(token);
  else if (ec != std::errc() || stop != token.data() + token.size() || !std::isfinite(value))
    fail_at(pos_, fmt::format("{} in the range of a float", expected), describe_at(pos_));
  pos_ += token.size();
  return value;
}

std::string JsonCursor::string(std::string_view expected) {
  if (peek() != Kind::string) fail(expected);
  const std::size_t end = end_of_string(text_, pos_);
  // The validator has read the text: escapes are complete, \u has four hex digits, surrogates come paired.
  std::string out;
  const auto hex4 = [&](std::size_t at) {
    unsigned v = 0;
    for (std::size_t i = at; i < at + 4 && i < end; ++i) {
      const char c = text_[i];
      v = v * 16 + static_cast<unsigned>(c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10);
    }
    return v;
  };
  for (std::size_t i = pos_ + 1; i + 1 < end; ++i) {
    if (text_[i] != '\\') {
      out += text_[i];
      continue;
    }
    const char c = text_[++i];
    switch (c) {
      case 'b': out += '\b'; break;
      case 'f': out += '\f'; break;
      case 'n': out += '\n'; break;
      case 'r': out += '\r'; break;
      case 't': out += '\t'; break;
      case 'u': {
        unsigned code = hex4(i + 1);
        i += 4;
        if (code >= 0xD800 && code < 0xDC00 && i + 6 < end) {  // a surrogate pair: \uD83D\uDE00
          code = 0x10000 + ((code - 0xD800) << 10) + (hex4(i + 3) - 0xDC00);
          i += 6;
        }
        if (code < 0x80) {
          out += static_cast<char>(code);
        } else if (code < 0x800) {
          out += static_cast<char>(0xC0 | (code >> 6));
          out += static_cast<char>(0x80 | (code & 0x3F));
        } else if (code < 0x10000) {
          out += static_cast<char>(0xE0 | (code >> 12));
          out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
          out += static_cast<char>(0x80 | (code & 0x3F));
        } else {
          out += static_cast<char>(0xF0 | (code >> 18));
          out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
          out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
          out += static_cast<char>(0x80 | (code & 0x3F));
        }
        break;
      }
      default: out += c;  // " \ /
    }
  }
  pos_ = end;
  return out;
}

bool JsonCursor::null() {
  if (peek() != Kind::null) return false;
  pos_ += 4;
  return true;
}

std::size_t JsonCursor::end_of_value(std::size_t offset) const {
  if (offset >= text_.size()) return offset;
  const char first = text_[offset];
  if (first == '"') return end_of_string(text_, offset);
  if (first != '[' && first != '{') {
    std::size_t end = offset;
    while (end < text_.size() && (in_number_token(text_[end]) || (text_[end] >= 'a' && text_[end] <= 'z'))) ++end;
    return end;
  }
  int depth = 0;
  for (std::size_t i = offset; i < text_.size();) {
    const char c = text_[i];
    if (c == '"') {
      i = end_of_string(text_, i);
      continue;
    }
    if (c == '[' || c == '{') ++depth;
    if ((c == ']' || c == '}') && --depth == 0) return i + 1;
    ++i;
  }
  return text_.size();
}

void JsonCursor::skip() {
  skip_space();
  pos_ = end_of_value(pos_);
}

std::string JsonCursor::describe_at(std::size_t offset) const {
  if (offset >= text_.size()) return "the end of the file";
  const std::size_t end = end_of_value(offset);
  switch (text_[offset]) {
    case '{': return "an object";
    case '[': {
      std::size_t count = 0;
      for (std::size_t i = offset + 1; i + 1 < end;) {
        if (is_json_space(text_[i]) || text_[i] == ',') {
          ++i;
          continue;
        }
        ++count;
        i = end_of_value(i);
      }
      return fmt::format("an array of {}", count);
    }
    default: {
      std::string token(text_.substr(offset, end - offset));
      if (token.size() > 40) token = token.substr(0, 37) + "...";
      if (text_[offset] == '"') return fmt::format("the string {}", token);
      if (text_[offset] == 't' || text_[offset] == 'f' || text_[offset] == 'n') return token;
      return fmt::format("{} (number)", token);
    }
  }
}

void JsonCursor::fail(std::string_view expected) {
  skip_space();
  fail_at(pos_, expected, describe_at(pos_));
}

void JsonCursor::fail_at(std::size_t offset, std::string_view expected, std::string_view found) const {
  cursor_.fail(cursor_.location_at(offset), expected, found);
}

}  // namespace marionette
