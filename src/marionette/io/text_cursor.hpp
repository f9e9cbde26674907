#pragma once
// A position in a text being parsed, with its line and column, and errors of the form
// FILE:LINE:COL: expected X, found Y. Line ends may be LF, CRLF or CR.
#include <string>
#include <string_view>

namespace marionette {

struct TextLocation {
  int line = 1;
  int column = 1;
};

class TextCursor {
 public:
  TextCursor(std::string_view text, std::string_view file) : text_(text), file_(file) {}

  bool at_end() const { return pos_ >= text_.size(); }
  bool at_line_end() const { return at_end() || text_[pos_] == '\n' || text_[pos_] == '\r'; }
  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return text_.size() - pos_; }
  TextLocation location() const { return {line_, static_cast<int>(pos_ - line_start_) + 1}; }
  std::string_view file() const { return file_; }

  // Spaces and tabs (and other blanks) within the line.
  void skip_blanks() {
    while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
  }
  // Blanks and line ends.
  void skip_whitespace();
  // Consumes one line end if the cursor is on one.
  void skip_line_end();

  // The next run of non-whitespace characters (empty at the end of the text); skips whitespace first.
  std::string_view word();
  std::string_view peek_word();
  // The rest of the current line, trimmed of blanks, the line end not consumed.
  std::string_view rest_of_line();

  // Numbers in the C locale: "-0", ".5", "1e-05", an optional leading '+'. Skips whitespace first.
  double number(std::string_view what = "a number");
  long long integer(std::string_view what, long long min, long long max);

  // Describes the next token for "found ...": a quoted word, "end of line" or "end of file".
  std::string describe_next() const;
  static std::string quote(std::string_view token);

  [[noreturn]] void fail(TextLocation at, std::string_view expected, std::string_view found) const;
  // Fails at the next token, described by describe_next().
  [[noreturn]] void fail_expected(std::string_view expected);
  std::string warning(TextLocation at, std::string_view message) const;

  // For loops that scan the text themselves (motion rows): the text, and the location of any offset in it
  // (found by counting lines from the start: for messages, not for every token).
  const char* data() const { return text_.data(); }
  TextLocation location_at(std::size_t offset) const;

  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; }
  static bool is_space(char c) { return is_blank(c) || c == '\n' || c == '\r'; }

 private:
  std::string_view text_;
  std::string_view file_;
  std::size_t pos_ = 0;
  std::size_t line_start_ = 0;
  int line_ = 1;
};

}  // namespace marionette
