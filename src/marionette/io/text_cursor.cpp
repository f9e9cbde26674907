#include "marionette/io/text_cursor.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "marionette/io/input_error.hpp"
#include "marionette/io/number.hpp"

namespace marionette {

void TextCursor::skip_line_end() {
  if (at_end()) return;
  if (text_[pos_] == '\r') {
    ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
  } else if (text_[pos_] == '\n') {
    ++pos_;
  } else {
    return;
  }
  ++line_;
  line_start_ = pos_;
}

void TextCursor::skip_whitespace() {
  for (;;) {
    skip_blanks();
    if (at_end() || (text_[pos_] != '\n' && text_[pos_] != '\r')) return;
    skip_line_end();
  }
}

TextLocation TextCursor::location_at(std::size_t offset) const {
  TextLocation at;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset && i < text_.size(); ++i) {
    const bool crlf = text_[i] == '\r' && i + 1 < text_.size() && text_[i + 1] == '\n';
    if ((text_[i] == '\n' || text_[i] == '\r') && !crlf) {
      ++at.line;
      line_start = i + 1;
    }
  }
  at.column = static_cast<int>(offset - line_start) + 1;
  return at;
}

std::string_view TextCursor::peek_word() {
  skip_whitespace();
  std::size_t end = pos_;
  while (end < text_.size() && !is_space(text_[end])) ++end;
  return text_.substr(pos_, end - pos_);
}

std::string_view TextCursor::word() {
  const std::string_view w = peek_word();
  pos_ += w.size();
  return w;
}

std::string_view TextCursor::rest_of_line() {
  skip_blanks();
  const std::size_t begin = pos_;
  while (!at_line_end()) ++pos_;
  std::size_t end = pos_;
  while (end > begin && is_blank(text_[end - 1])) --end;
  return text_.substr(begin, end - begin);
}

double TextCursor::number(std::string_view what) {
  skip_whitespace();
  const TextLocation at = location();
  const std::string_view token = peek_word();
  std::string_view digits = token;
  if (!digits.empty() && digits[0] == '+' && (digits.size() < 2 || digits[1] != '-')) digits.remove_prefix(1);
  double value = 0.0;
  const char* const end = parse_number(digits.data(), digits.data() + digits.size(), value);
  if (end != digits.data() + digits.size()) fail(at, what, describe_next());
  if (!std::isfinite(value)) fail(at, fmt::format("{} (finite)", what), quote(token));
  pos_ += token.size();
  return value;
}

long long TextCursor::integer(std::string_view what, long long min, long long max) {
  skip_whitespace();
  const TextLocation at = location();
  const std::string_view token = peek_word();
  std::string_view digits = token;
  if (!digits.empty() && digits[0] == '+') digits.remove_prefix(1);
  long long value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || end != digits.data() + digits.size() || value < min || value > max)
    fail(at, what, quote(token));
  pos_ += token.size();
  return value;
}

std::string TextCursor::quote(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string out = "\"";
  for (std::size_t i = 0; i < token.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += fmt::format("\\x{:02x}", c);
    }
  }
  if (token.size() > kMax) out += "...";
  out += '"';
  return out;
}

std::string TextCursor::describe_next() const {
  std::size_t p = pos_;
  while (p < text_.size() && is_blank(text_[p])) ++p;
  if (p >= text_.size()) return "end of file";
  if (text_[p] == '\n' || text_[p] == '\r') return "end of line";
  std::size_t end = p;
  while (end < text_.size() && !is_space(text_[end])) ++end;
  return quote(text_.substr(p, end - p));
}

void TextCursor::fail(TextLocation at, std::string_view expected, std::string_view found) const {
  throw InputError(fmt::format("{}:{}:{}: expected {}, found {}", file_, at.line, at.column, expected, found));
}

void TextCursor::fail_expected(std::string_view expected) {
  skip_whitespace();
  fail(location(), expected, describe_next());
}

std::string TextCursor::warning(TextLocation at, std::string_view message) const {
  return fmt::format("{}:{}:{}: warning: {}", file_, at.line, at.column, message);
}

}  // namespace marionette
