// The worldfile lexer: Stage's token classes, with offsets, over any bytes at all.
#include "world/worldfile_lexer.h"

#include <cstdio>
#include <string>

#include "syntax/token_check.h"

namespace spbd::world {
namespace {

bool is_letter(unsigned char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_digit(unsigned char c) { return c >= '0' && c <= '9'; }
bool is_blank(unsigned char c) { return c == ' ' || c == '\t'; }
bool is_newline(unsigned char c) { return c == '\n' || c == '\r'; }
bool is_number_start(unsigned char c) { return is_digit(c) || c == '+' || c == '-' || c == '.'; }
bool is_word_char(unsigned char c) {
  return is_letter(c) || is_digit(c) || c == '.' || c == '-' || c == '_' || c == '[' || c == ']';
}
// A number runs on over letters too, so that 1e-3 or 0.5m is one (bad) token, not two.
bool is_number_char(unsigned char c) {
  return is_letter(c) || is_digit(c) || c == '.' || c == '-' || c == '+' || c == '_';
}
bool starts_token(unsigned char c) {
  return is_letter(c) || is_number_start(c) || is_blank(c) || is_newline(c) || c == '#' || c == '"' ||
         c == '(' || c == ')' || c == '[' || c == ']';
}

std::string hex_byte(unsigned char c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", c);
  return buf;
}

class Lexer {
 public:
  Lexer(std::string_view text, WfFileReport& report) : t_(text), report_(report) {}

  std::vector<WfToken> run() {
    if (size_t nul = t_.find('\0'); nul != std::string_view::npos) {
      report_.error(at(nul), "binary data (a NUL byte): a worldfile is text");
      return {WfToken{WfTokenKind::End, at(t_.size()), 0}};
    }
    if (t_.starts_with("\xEF\xBB\xBF")) {
      report_.error(0, "the file starts with a UTF-8 byte-order mark, which Stage cannot read");
      pos_ = 3;
    }
    while (pos_ < t_.size() && !report_.full()) next();
    out_.push_back({WfTokenKind::End, at(t_.size()), 0});
    return std::move(out_);
  }

 private:
  static uint32_t at(size_t offset) { return static_cast<uint32_t>(offset); }
  unsigned char byte(size_t i) const { return static_cast<unsigned char>(t_[i]); }

  void add(WfTokenKind kind, size_t begin, size_t end) { out_.push_back({kind, at(begin), at(end - begin)}); }

  size_t run_while(size_t i, bool (*keep)(unsigned char)) const {
    while (i < t_.size() && keep(byte(i))) ++i;
    return i;
  }

  void next() {
    unsigned char c = byte(pos_);
    size_t start = pos_;
    if (is_blank(c))
      pos_ = run_while(pos_, is_blank);
    else if (c == '\n')
      add(WfTokenKind::Newline, start, ++pos_);
    else if (c == '\r') {
      pos_ += pos_ + 1 < t_.size() && t_[pos_ + 1] == '\n' ? 2 : 1;
      add(WfTokenKind::Newline, start, pos_);
    } else if (c == '#')
      comment();
    else if (c == '"')
      string();
    else if (c == '(')
      add(WfTokenKind::Open, start, ++pos_);
    else if (c == ')')
      add(WfTokenKind::Close, start, ++pos_);
    else if (c == '[')
      add(WfTokenKind::OpenTuple, start, ++pos_);
    else if (c == ']')
      add(WfTokenKind::CloseTuple, start, ++pos_);
    else if (is_letter(c))
      add(WfTokenKind::Word, start, pos_ = run_while(pos_, is_word_char));
    else if (is_number_start(c))
      add(WfTokenKind::Number, start, pos_ = run_while(pos_, is_number_char));
    else
      bad_bytes();
  }

  // comment := "#" { any byte but a line end }
  void comment() {
    size_t end = pos_;
    while (end < t_.size() && !is_newline(byte(end))) ++end;
    std::string_view body = t_.substr(pos_, end - pos_);
    if (!warned_comment_ && syntax::find_invalid_utf8(body) != std::string_view::npos) {
      report_.warning(at(pos_ + syntax::find_invalid_utf8(body)),
                      "this comment is not UTF-8 text (Stage skips comments, and so does spbd)");
      warned_comment_ = true;
    }
    pos_ = end;
  }

  // string := '"' { any byte but '"' and line ends } '"'
  void string() {
    size_t start = pos_;
    size_t end = pos_ + 1;
    while (end < t_.size() && t_[end] != '"' && !is_newline(byte(end))) ++end;
    bool closed = end < t_.size() && t_[end] == '"';
    std::string_view body = t_.substr(start + 1, end - start - 1);
    if (size_t bad = syntax::find_invalid_utf8(body); bad != std::string_view::npos)
      report_.error(at(start + 1 + bad),
                    "this string is not UTF-8 text (byte " + hex_byte(byte(start + 1 + bad)) + ")");
    if (!closed) report_.error(at(start), "unterminated string: the closing '\"' is missing on this line");
    pos_ = closed ? end + 1 : end;
    add(WfTokenKind::String, start, pos_);
  }

  // A run of bytes that start no token is one error, so that binary data stays short.
  void bad_bytes() {
    size_t start = pos_;
    unsigned char c = byte(start);
    std::string message;
    size_t char_end = start + 1;
    while (char_end < t_.size() && char_end - start < 4 && (byte(char_end) & 0xC0) == 0x80) ++char_end;
    std::string_view ch = t_.substr(start, char_end - start);
    if (c >= 0x80 && syntax::find_invalid_utf8(ch) != std::string_view::npos)
      message = "byte " + hex_byte(c) + " is not UTF-8 text: is this a worldfile?";
    else if (c < 0x20 || c == 0x7F)
      message = "unexpected control character " + hex_byte(c);
    else
      message = "unexpected character '" + std::string(ch) + "'";
    report_.error(at(start), message);
    ++pos_;
    while (pos_ < t_.size() && !starts_token(byte(pos_))) ++pos_;
  }

  std::string_view t_;
  WfFileReport& report_;
  size_t pos_ = 0;
  bool warned_comment_ = false;
  std::vector<WfToken> out_;
};

}  // namespace

std::string_view token_text(std::string_view text, const WfToken& token) {
  std::string_view s = text.substr(token.offset, token.length);
  if (token.kind != WfTokenKind::String || s.empty()) return s;
  s.remove_prefix(1);
  if (!s.empty() && s.back() == '"') s.remove_suffix(1);
  return s;
}

std::vector<WfToken> lex_worldfile(std::string_view text, WfFileReport& report) {
  return Lexer(text, report).run();
}

}  // namespace spbd::world
