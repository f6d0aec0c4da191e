// The lexer: one pass over bytes into arrays reserved for the most tokens the text can hold.
#include "spbd/syntax/lexer.h"

#include <array>
#include <cassert>
#include <cstring>

#include "syntax/token_check.h"
#include "syntax/tokens.h"

namespace spbd::syntax {
namespace {

// One-byte tokens by byte (Eof: none), then the bytes that start other tokens by class,
// so that lex_text() dispatches with one table look-up and one switch.
constexpr std::array<TokenKind, 256> make_one_byte_kinds() {
  std::array<TokenKind, 256> k{};
  k.fill(TokenKind::Eof);
  k['{'] = TokenKind::LBrace, k['}'] = TokenKind::RBrace, k['('] = TokenKind::LParen;
  k[')'] = TokenKind::RParen, k[','] = TokenKind::Comma, k['='] = TokenKind::Equals;
  k['@'] = TokenKind::At, k[';'] = TokenKind::Semicolon, k['\n'] = TokenKind::Newline;
  return k;
}
constexpr auto kOneByteKind = make_one_byte_kinds();

enum CharClass : uint8_t { kOther, kSpace, kCR, kHash, kIdentStart, kDigit, kQuote, kMinus, kPlus, kDot };

constexpr std::array<uint8_t, 256> make_classes() {
  std::array<uint8_t, 256> c{};
  c[' '] = c['\t'] = c['\f'] = c['\v'] = kSpace;
  c['\r'] = kCR;
  c['#'] = kHash;
  for (int ch = 'a'; ch <= 'z'; ++ch) c[ch] = kIdentStart;
  for (int ch = 'A'; ch <= 'Z'; ++ch) c[ch] = kIdentStart;
  c['_'] = kIdentStart;
  for (int ch = '0'; ch <= '9'; ++ch) c[ch] = kDigit;
  c['"'] = kQuote, c['-'] = kMinus, c['+'] = kPlus, c['.'] = kDot;
  return c;
}
constexpr auto kClass = make_classes();

constexpr std::array<bool, 256> make_ident_chars() {
  std::array<bool, 256> c{};
  for (int ch = 0; ch < 256; ++ch) c[ch] = kClass[ch] == kIdentStart || kClass[ch] == kDigit;
  return c;
}
constexpr auto kIdentChar = make_ident_chars();

bool is_ident_char(uint8_t b) { return kIdentChar[b]; }
bool is_digit(uint8_t b) { return kClass[b] == kDigit; }

struct Keyword {
  std::string_view word;
  TokenKind kind;
};
constexpr Keyword kKeywords[] = {
    {"task", TokenKind::KwTask},   {"from", TokenKind::KwFrom},       {"until", TokenKind::KwUntil},
    {"achieve", TokenKind::KwAchieve}, {"and", TokenKind::KwAnd},     {"or", TokenKind::KwOr},
    {"not", TokenKind::KwNot},     {"loop", TokenKind::KwLoop},       {"break", TokenKind::KwBreak},
    {"when", TokenKind::KwWhen},   {"on", TokenKind::KwOn},           {"seen", TokenKind::KwSeen},
    {"guessed", TokenKind::KwGuessed},
};

// Does w, of length N - 1, spell kw? A comparison of a constant length compiles to a few
// loads, where string_view's == calls memcmp.
template <size_t N>
bool spells(std::string_view w, const char (&kw)[N]) {
  return std::memcmp(w.data(), kw, N - 1) == 0;
}

// Keywords by length and first letter: at most one comparison per word (it is every
// word of the text).
TokenKind word_kind(std::string_view w) {
  using K = TokenKind;
  switch (w.size()) {
    case 1: return w[0] == '_' ? K::Underscore : K::Ident;
    case 2: return w[0] != 'o' ? K::Ident : w[1] == 'r' ? K::KwOr : w[1] == 'n' ? K::KwOn : K::Ident;
    case 3: return spells(w, "and") ? K::KwAnd : spells(w, "not") ? K::KwNot : K::Ident;
    case 4:
      switch (w[0]) {
        case 't': return spells(w, "task") ? K::KwTask : K::Ident;
        case 'f': return spells(w, "from") ? K::KwFrom : K::Ident;
        case 'l': return spells(w, "loop") ? K::KwLoop : K::Ident;
        case 'w': return spells(w, "when") ? K::KwWhen : K::Ident;
        case 's': return spells(w, "seen") ? K::KwSeen : K::Ident;
        default: return K::Ident;
      }
    case 5: return spells(w, "until") ? K::KwUntil : spells(w, "break") ? K::KwBreak : K::Ident;
    case 7: return spells(w, "achieve") ? K::KwAchieve : spells(w, "guessed") ? K::KwGuessed : K::Ident;
    default: return K::Ident;
  }
}

// Scanners: each takes the text (s, followed by a '\0') and the position of a token's
// first byte, and returns the position after the token. Free functions over locals, so
// that the lexer's state stays in registers.
//
// The byte at i <= size is s[i]: the '\0' after the text is taken in by no loop, so loops
// stop at the end without comparing positions.
uint8_t at(const char* s, size_t i) { return static_cast<uint8_t>(s[i]); }

bool starts_number(const char* s, size_t i) {
  return is_digit(at(s, i)) || (at(s, i) == '.' && is_digit(at(s, i + 1)));
}

// number -> [+-] (digits [. digits] | . digits) [e [+-] digits]; trailing letters
// ("0.2m") stay in the token so that the parser can say what is wrong with it. A token
// of digits with at most one '.' is well-formed (it has a digit: see starts_number);
// others are checked in full, and `suspect` is set if they are not.
size_t scan_number(const char* s, size_t i, bool& suspect) {
  size_t start = i;
  if (at(s, i) == '-' || at(s, i) == '+') ++i;
  int dots = 0;
  for (uint8_t c; is_digit(c = at(s, i)) || c == '.'; ++i) dots += c == '.';
  size_t plain_end = i;
  if ((at(s, i) == 'e' || at(s, i) == 'E') &&
      (is_digit(at(s, i + 1)) || ((at(s, i + 1) == '-' || at(s, i + 1) == '+') && is_digit(at(s, i + 2)))))
    i += 2;
  while (is_ident_char(at(s, i)) || at(s, i) == '.') ++i;
  if ((dots > 1 || i != plain_end) && !is_well_formed_number(std::string_view(s + start, i - start)))
    suspect = true;
  return i;
}

// A comment runs to the line end, the '\r' of a "\r\n" left out. Eight bytes at a time
// (a comment may be megabytes long), noting any byte >= 0x80 for the UTF-8 check.
size_t scan_comment(const char* s, size_t i, size_t n, bool& suspect) {
  const char* p = s + i;
  const char* end = s + n;
  uint64_t bytes_or = 0;
  for (uint64_t w; end - p >= 8; p += 8) {
    std::memcpy(&w, p, 8);
    uint64_t x = w ^ 0x0A0A0A0A0A0A0A0Au;  // a zero byte where w has '\n'
    if ((x - 0x0101010101010101u) & ~x & 0x8080808080808080u) break;
    bytes_or |= w;
  }
  while (p < end && *p != '\n') bytes_or |= static_cast<uint8_t>(*p++);
  suspect |= (bytes_or & 0x8080808080808080u) != 0;
  i = static_cast<size_t>(p - s);
  if (p < end && s[i - 1] == '\r') --i;  // i - 1 is at least the '#'
  return i;
}

// string -> '"' { char | '\"' | '\\' } '"' ; on one line. An unterminated string is
// still a String token (ending at the line's end); check_tokens reports it.
size_t scan_string(const char* s, size_t i, size_t n, bool& suspect) {
  ++i;
  uint8_t bytes_or = 0;
  while (i < n) {
    char c = s[i];
    bytes_or |= static_cast<uint8_t>(c);
    if (c == '"') {
      suspect |= (bytes_or & 0x80) != 0;
      return i + 1;
    }
    if (c == '\n' || (c == '\r' && at(s, i + 1) == '\n')) break;
    if (c == '\\' && i + 1 < n && s[i + 1] != '\n') bytes_or |= static_cast<uint8_t>(s[++i]);
    ++i;
  }
  suspect = true;
  return i;
}

// Where tokens go: two arrays with room for every token (TokenArrays), or a vector (lex()).
struct ArraySink {
  uint32_t* offsets;
  TokenKind* kinds;
  size_t n = 0;
  void push(size_t offset, TokenKind k) {
    offsets[n] = static_cast<uint32_t>(offset);
    kinds[n++] = k;
  }
};
struct VectorSink {
  std::vector<Token>* out;
  void push(size_t offset, TokenKind k) { out->push_back({static_cast<uint32_t>(offset), k}); }
};

// Lexes `text` into `sink` (a copy is used, so that its fields stay in registers, and
// copied back). Returns whether a token may need a diagnostic (see lex_into).
template <class Sink>
bool lex_text(std::string_view text, Sink& sink) {
  using K = TokenKind;
  const char* s = text.data();
  size_t n = text.size(), i = 0;
  Sink out = sink;
  bool suspect = false;
  K last = K::Eof;          // the kind of the last token pushed (Eof: none yet)
  bool last_alone = false;  // the last token pushed is a stray punctuation character
  while (i < n) {
    size_t start = i;
    bool alone = false;  // a stray punctuation character: merged with neither side
    uint8_t c = at(s, i);
    K k = kOneByteKind[c];
    // A conditional branch for the one-byte tokens (37 % of all) is mispredicted less
    // often than the switch's indirect jump: 3.5 % faster parsing in all.
    if (k != K::Eof) {
      ++i;
    } else switch (kClass[c]) {
      case kSpace:
        while (kClass[at(s, ++i)] == kSpace) {}
        k = K::Whitespace;
        break;
      case kCR:
        k = at(s, i + 1) == '\n' ? K::Newline : K::Whitespace;
        i += k == K::Newline ? 2 : 1;
        break;
      case kHash: i = scan_comment(s, i, n, suspect), k = K::Comment; break;
      case kIdentStart:
        while (is_ident_char(at(s, ++i))) {}
        k = word_kind(std::string_view(s + start, i - start));
        break;
      case kDigit: i = scan_number(s, i, suspect), k = K::Number; break;
      case kQuote: i = scan_string(s, i, n, suspect), k = K::String; break;
      case kMinus:
      case kPlus:
      case kDot:
        if (at(s, i) == '-' && at(s, i + 1) == '>') {
          i += 2, k = K::Arrow;
        } else if (starts_number(s, at(s, i) == '.' ? i : i + 1)) {
          i = scan_number(s, i, suspect), k = K::Number;
        } else {
          ++i, k = K::Error, alone = true;
        }
        break;
      default: ++i, k = K::Error; break;
    }
    // Runs of bad bytes make one Error token, so binary input stays small.
    if (k == K::Error) {
      suspect = true;
      if (!alone && !last_alone && last == K::Error) continue;
    }
    last_alone = alone;
    last = k;
    out.push(start, k);
    // A single space after a token is the commonest token of all: taken here, it costs a
    // conditional branch instead of a trip through the switch (1.4 % faster in all).
    if (at(s, i) == ' ' && kClass[at(s, i + 1)] != kSpace) {
      last = K::Whitespace, last_alone = false;
      out.push(i++, K::Whitespace);
    }
  }
  out.push(n, K::Eof);
  sink = out;
  return suspect;
}

}  // namespace

bool lex_into(std::string_view text, TokenArrays& out) {
  assert(text.data()[text.size()] == '\0');
  // Every token but Eof holds at least one byte. The arrays are mapped when large, so
  // what is reserved and not used costs no memory, and shrinking them copies nothing.
  out.offsets.set_size(0);
  out.kinds.set_size(0);
  out.offsets.reserve(text.size() + 1);
  out.kinds.reserve(text.size() + 1);
  ArraySink sink{out.offsets.data(), out.kinds.data()};
  bool suspect = lex_text(text, sink);
  out.offsets.set_size(sink.n);
  out.kinds.set_size(sink.n);
  out.offsets.shrink_to_fit();
  out.kinds.shrink_to_fit();
  return suspect;
}

std::vector<Token> lex(std::string_view text) {
  std::string terminated(text);  // the lexer reads the '\0' after the text
  std::vector<Token> out;
  out.reserve(text.size() / 2 + 16);  // realistic text has ~0.37 tokens a byte
  VectorSink sink{&out};
  lex_text(std::string_view(terminated), sink);
  return out;
}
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
    case TokenKind::KwGuessed: return "'guessed'";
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

// These are asked of the first word of every step: length and first letter are compared
// before the call to memcmp that == makes.
bool is_motor_state(std::string_view word) {
  for (auto m : kMotorStates)
    if (m.size() == word.size() && m[0] == word[0] && m == word) return true;
  return false;
}

const CommandSpec* find_command(std::string_view word) {
  for (const auto& c : kCommands)
    if (c.name.size() == word.size() && c.name[0] == word[0] && c.name == word) return &c;
  return nullptr;
}

}  // namespace spbd::syntax
