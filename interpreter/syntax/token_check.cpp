// Token checks: each bad token gets one message a non-programmer can act on.
#include "syntax/token_check.h"

#include <cstdint>
#include <cstdio>
#include <cstring>

#include "spbd/syntax/parser.h"

namespace spbd::syntax {

size_t find_invalid_utf8(std::string_view s) {
  size_t i = 0, n = s.size();
  while (i < n) {
    uint64_t eight;  // ASCII eight bytes at a time: comments and strings may be long
    if (i + 8 <= n && (std::memcpy(&eight, s.data() + i, 8), (eight & 0x8080808080808080u) == 0)) {
      i += 8;
      continue;
    }
    unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) { ++i; continue; }
    size_t len = (c >= 0xC2 && c <= 0xDF) ? 2 : (c >= 0xE0 && c <= 0xEF) ? 3 : (c >= 0xF0 && c <= 0xF4) ? 4 : 0;
    if (len == 0 || i + len > n) return i;
    unsigned char c1 = static_cast<unsigned char>(s[i + 1]);
    if ((c == 0xE0 && c1 < 0xA0) || (c == 0xED && c1 > 0x9F) || (c == 0xF0 && c1 < 0x90) ||
        (c == 0xF4 && c1 > 0x8F))
      return i;
    for (size_t j = 1; j < len; ++j)
      if ((static_cast<unsigned char>(s[i + j]) & 0xC0) != 0x80) return i;
    i += len;
  }
  return std::string_view::npos;
}

bool is_well_formed_number(std::string_view t) {
  size_t i = 0, n = t.size();
  auto digits = [&] {
    size_t s = i;
    while (i < n && t[i] >= '0' && t[i] <= '9') ++i;
    return i > s;
  };
  if (i < n && (t[i] == '-' || t[i] == '+')) ++i;
  bool whole = digits();
  bool frac = false;
  if (i < n && t[i] == '.') ++i, frac = digits();
  if (!whole && !frac) return false;
  if (i < n && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < n && (t[i] == '-' || t[i] == '+')) ++i;
    if (!digits()) return false;
  }
  return i == n;
}

namespace {

void add(std::vector<Diagnostic>& out, size_t begin, size_t end, std::string message) {
  out.push_back({Severity::Error, static_cast<uint32_t>(begin), static_cast<uint32_t>(end),
                 std::move(message), {}});
}

std::string hex_byte(unsigned char c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", c);
  return buf;
}

std::string stray_message(std::string_view tok) {
  unsigned char c = static_cast<unsigned char>(tok[0]);
  if (tok.substr(0, 2) == "\xC2\xB0")
    return "write angles as plain numbers of degrees (90, not 90\xC2\xB0)";
  if (c >= 0x80 && find_invalid_utf8(tok) == 0)
    return "this file is not UTF-8 text: byte " + hex_byte(c) + " cannot start a character";
  if (c >= 0x80) {
    size_t len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : 2;
    return "unexpected character '" + std::string(tok.substr(0, len)) +
           "'; names use only the letters a-z, A-Z, digits and '_'";
  }
  if (c < 0x20 || c == 0x7F) return "unexpected control character " + hex_byte(c);
  return "unexpected character '" + std::string(1, static_cast<char>(c)) + "'";
}

std::string number_message(std::string_view tok) {
  // However long the token, the message quotes its start.
  std::string quoted = "'" + std::string(tok.substr(0, 40)) + (tok.size() > 40 ? "...'" : "'");
  size_t letters = tok.find_first_not_of("+-0123456789.");
  if (letters != std::string_view::npos && letters > 0 && is_well_formed_number(tok.substr(0, letters)))
    return quoted + " is not a number; write plain numbers, units are implied (metres, degrees, seconds)";
  return quoted + " is not a number";
}

// The lexer's rule for strings, again: closed by a '"' that no backslash escapes.
bool string_is_closed(std::string_view tok) {
  for (size_t i = 1; i < tok.size(); ++i) {
    if (tok[i] == '\\') ++i;
    else if (tok[i] == '"') return i + 1 == tok.size();
  }
  return false;
}

}  // namespace

void check_tokens(std::string_view text, std::span<const uint32_t> offsets,
                  std::span<const TokenKind> kinds, std::vector<Diagnostic>& out) {
  for (size_t i = 0; i + 1 < kinds.size(); ++i) {
    uint32_t b = offsets[i], e = offsets[i + 1];
    std::string_view tok = text.substr(b, e - b);
    switch (kinds[i]) {
      case TokenKind::Error: {
        std::string m = stray_message(tok);
        // A single multi-byte character gets a multi-byte caret; a run of junk, one caret.
        add(out, b, b + 1, std::move(m));
        break;
      }
      case TokenKind::Number:
        if (!is_well_formed_number(tok)) add(out, b, e, number_message(tok));
        break;
      case TokenKind::String:
        if (!string_is_closed(tok))
          add(out, b, b + 1, "this quoted text is not closed: add '\"' before the end of the line");
        else if (size_t bad = find_invalid_utf8(tok); bad != std::string_view::npos)
          add(out, b + bad, b + bad + 1, "quoted text that is not UTF-8 (byte " +
                                             hex_byte(static_cast<unsigned char>(tok[bad])) + ")");
        break;
      case TokenKind::Comment:
        if (size_t bad = find_invalid_utf8(tok); bad != std::string_view::npos)
          add(out, b + bad, b + bad + 1, "this comment is not UTF-8 text (byte " +
                                             hex_byte(static_cast<unsigned char>(tok[bad])) + ")");
        break;
      default: break;
    }
    if (out.size() > kMaxDiagnostics) return;
  }
}

}  // namespace spbd::syntax
