// The lexer: one pass over bytes, no allocation beyond the token vector.
#include "spbd/syntax/lexer.h"

#include <array>
#include <utility>

namespace spbd::syntax {
namespace {

enum CharClass : uint8_t { kOther, kSpace, kNewline, kCR, kHash, kIdentStart, kDigit, kPunct };

constexpr std::array<uint8_t, 256> make_classes() {
  std::array<uint8_t, 256> c{};
  c[' '] = c['\t'] = c['\f'] = c['\v'] = kSpace;
  c['\n'] = kNewline;
  c['\r'] = kCR;
  c['#'] = kHash;
  for (int ch = 'a'; ch <= 'z'; ++ch) c[ch] = kIdentStart;
  for (int ch = 'A'; ch <= 'Z'; ++ch) c[ch] = kIdentStart;
  c['_'] = kIdentStart;
  for (int ch = '0'; ch <= '9'; ++ch) c[ch] = kDigit;
  for (char ch : std::string_view("{}(),=@;\"-+.")) c[static_cast<uint8_t>(ch)] = kPunct;
  return c;
}
constexpr auto kClass = make_classes();

bool is_ident_char(uint8_t b) { return kClass[b] == kIdentStart || kClass[b] == kDigit; }

struct Keyword {
  std::string_view word;
  TokenKind kind;
};
constexpr Keyword kKeywords[] = {
    {"task", TokenKind::KwTask},   {"from", TokenKind::KwFrom},       {"until", TokenKind::KwUntil},
    {"achieve", TokenKind::KwAchieve}, {"and", TokenKind::KwAnd},     {"or", TokenKind::KwOr},
    {"not", TokenKind::KwNot},     {"loop", TokenKind::KwLoop},       {"break", TokenKind::KwBreak},
    {"when", TokenKind::KwWhen},   {"on", TokenKind::KwOn},           {"seen", TokenKind::KwSeen},
};

TokenKind word_kind(std::string_view w) {
  if (w == "_") return TokenKind::Underscore;
  for (const auto& k : kKeywords)
    if (k.word == w) return k.kind;
  return TokenKind::Ident;
}

class Lexer {
 public:
  explicit Lexer(std::string_view text) : t_(text) {}

  std::vector<Token> run() {
    std::vector<Token> out;
    out.reserve(t_.size() / 3 + 16);
    while (pos_ < t_.size()) {
      size_t start = pos_;
      TokenKind k = next();
      // Runs of bad bytes make one Error token, so binary input stays small; a stray
      // punctuation character is an Error token of its own, merged with neither side.
      bool alone = std::exchange(error_closed_, false);
      if (k == TokenKind::Error && !alone && !last_alone_ && !out.empty() &&
          out.back().kind == TokenKind::Error)
        continue;
      last_alone_ = k == TokenKind::Error && alone;
      out.push_back({static_cast<uint32_t>(start), k});
    }
    out.push_back({static_cast<uint32_t>(t_.size()), TokenKind::Eof});
    return out;
  }

 private:
  uint8_t at(size_t i) const { return i < t_.size() ? static_cast<uint8_t>(t_[i]) : 0; }

  TokenKind next() {
    uint8_t b = at(pos_);
    switch (kClass[b]) {
      case kSpace: return span_while(TokenKind::Whitespace, kSpace);
      case kNewline: ++pos_; return TokenKind::Newline;
      case kCR:
        if (at(pos_ + 1) == '\n') { pos_ += 2; return TokenKind::Newline; }
        ++pos_;
        return TokenKind::Whitespace;
      case kHash: return comment();
      case kIdentStart: return word();
      case kDigit: return number();
      case kPunct: return punct(b);
      default: ++pos_; return TokenKind::Error;
    }
  }

  TokenKind span_while(TokenKind k, uint8_t cls) {
    while (pos_ < t_.size() && kClass[at(pos_)] == cls) ++pos_;
    return k;
  }

  // A comment runs to the line end, the '\r' of a "\r\n" left out (found with memchr:
  // a comment may be megabytes long).
  TokenKind comment() {
    size_t newline = t_.find('\n', pos_);
    if (newline == std::string_view::npos) {
      pos_ = t_.size();
    } else {
      pos_ = newline;
      if (t_[pos_ - 1] == '\r') --pos_;  // pos_ - 1 is at least the '#'
    }
    return TokenKind::Comment;
  }

  TokenKind word() {
    size_t start = pos_;
    while (pos_ < t_.size() && is_ident_char(at(pos_))) ++pos_;
    return word_kind(t_.substr(start, pos_ - start));
  }

  // number -> [+-] (digits [. digits] | . digits) [e [+-] digits]; trailing letters
  // ("0.2m") stay in the token so that the parser can say what is wrong with it.
  TokenKind number() {
    if (at(pos_) == '-' || at(pos_) == '+') ++pos_;
    while (kClass[at(pos_)] == kDigit || at(pos_) == '.') ++pos_;
    if ((at(pos_) == 'e' || at(pos_) == 'E') &&
        (kClass[at(pos_ + 1)] == kDigit ||
         ((at(pos_ + 1) == '-' || at(pos_ + 1) == '+') && kClass[at(pos_ + 2)] == kDigit)))
      pos_ += 2;
    while (pos_ < t_.size() && (is_ident_char(at(pos_)) || at(pos_) == '.')) ++pos_;
    return TokenKind::Number;
  }

  bool starts_number(size_t i) const {
    return kClass[at(i)] == kDigit || (at(i) == '.' && kClass[at(i + 1)] == kDigit);
  }

  TokenKind punct(uint8_t b) {
    switch (b) {
      case '{': ++pos_; return TokenKind::LBrace;
      case '}': ++pos_; return TokenKind::RBrace;
      case '(': ++pos_; return TokenKind::LParen;
      case ')': ++pos_; return TokenKind::RParen;
      case ',': ++pos_; return TokenKind::Comma;
      case '=': ++pos_; return TokenKind::Equals;
      case '@': ++pos_; return TokenKind::At;
      case ';': ++pos_; return TokenKind::Semicolon;
      case '"': return string();
      case '-':
        if (at(pos_ + 1) == '>') { pos_ += 2; return TokenKind::Arrow; }
        [[fallthrough]];
      case '+':
      case '.':
        if (starts_number(b == '.' ? pos_ : pos_ + 1)) return number();
        [[fallthrough]];
      default: ++pos_; error_closed_ = true; return TokenKind::Error;
    }
  }

  // string -> '"' { char | '\"' | '\\' } '"' ; on one line. An unterminated string is
  // still a String token (ending at the line's end); the parser reports it.
  TokenKind string() {
    ++pos_;
    while (pos_ < t_.size()) {
      char c = t_[pos_];
      if (c == '"') { ++pos_; return TokenKind::String; }
      if (c == '\n' || (c == '\r' && at(pos_ + 1) == '\n')) break;
      pos_ += (c == '\\' && pos_ + 1 < t_.size() && t_[pos_ + 1] != '\n') ? 2 : 1;
    }
    return TokenKind::String;
  }

  std::string_view t_;
  size_t pos_ = 0;
  bool error_closed_ = false;  // the Error token just made must not swallow the next one
  bool last_alone_ = false;    // the last token pushed is such an Error token
};

}  // namespace

std::vector<Token> lex(std::string_view text) { return Lexer(text).run(); }

std::string_view spelling(TokenKind kind) {
  switch (kind) {
    case TokenKind::LBrace: return "{";
    case TokenKind::RBrace: return "}";
    case TokenKind::LParen: return "(";
    case TokenKind::RParen: return ")";
    case TokenKind::Comma: return ",";
    case TokenKind::Equals: return "=";
    case TokenKind::At: return "@";
    case TokenKind::Semicolon: return ";";
    case TokenKind::Arrow: return "->";
    case TokenKind::Underscore: return "_";
    default: break;
  }
  for (const auto& k : kKeywords)
    if (k.kind == kind) return k.word;
  return {};
}

std::string_view describe(TokenKind kind) {
  switch (kind) {
    case TokenKind::LBrace: return "'{'";
    case TokenKind::RBrace: return "'}'";
    case TokenKind::LParen: return "'('";
    case TokenKind::RParen: return "')'";
    case TokenKind::Comma: return "','";
    case TokenKind::Equals: return "'='";
    case TokenKind::At: return "'@'";
    case TokenKind::Semicolon: return "';'";
    case TokenKind::Arrow: return "'->'";
    case TokenKind::Underscore: return "'_'";
    case TokenKind::KwTask: return "'task'";
    case TokenKind::KwFrom: return "'from'";
    case TokenKind::KwUntil: return "'until'";
    case TokenKind::KwAchieve: return "'achieve'";
    case TokenKind::KwAnd: return "'and'";
    case TokenKind::KwOr: return "'or'";
    case TokenKind::KwNot: return "'not'";
    case TokenKind::KwLoop: return "'loop'";
    case TokenKind::KwBreak: return "'break'";
    case TokenKind::KwWhen: return "'when'";
    case TokenKind::KwOn: return "'on'";
    case TokenKind::KwSeen: return "'seen'";
    case TokenKind::Whitespace: return "a space";
    case TokenKind::Newline: return "the end of the line";
    case TokenKind::Comment: return "a comment";
    case TokenKind::Ident: return "a name";
    case TokenKind::Number: return "a number";
    case TokenKind::String: return "a quoted file name";
    case TokenKind::Error: return "a stray character";
    case TokenKind::Eof: return "the end of the file";
  }
  return "a token";
}

bool is_motor_state(std::string_view word) {
  for (auto m : kMotorStates)
    if (m == word) return true;
  return false;
}

const CommandSpec* find_command(std::string_view word) {
  for (const auto& c : kCommands)
    if (c.name == word) return &c;
  return nullptr;
}

}  // namespace spbd::syntax
