// Tokens of the .task language: every byte of a file belongs to exactly one token.
#pragma once

#include <cstdint>
#include <string_view>

namespace spbd::syntax {

enum class TokenKind : uint8_t {
  // Trivia: kept in the tree, ignored by the grammar.
  Whitespace,  // spaces, tabs, form feeds, lone carriage returns
  Newline,     // "\n" or "\r\n"; also separates steps
  Comment,     // "#" to the end of the line
  // Significant tokens.
  Ident,
  Number,      // 12, -0.5, 1e3
  String,      // "demos/demo_3.json"
  LBrace,
  RBrace,
  LParen,
  RParen,
  Comma,
  Equals,
  At,
  Semicolon,
  Arrow,       // ->
  Underscore,  // _ (any)
  KwTask,
  KwFrom,
  KwUntil,
  KwAchieve,
  KwAnd,
  KwOr,
  KwNot,
  KwLoop,
  KwBreak,
  KwWhen,
  KwOn,
  KwSeen,
  KwGuessed,  // provenance: the guard is spbd's guess, not (yet) the user's choice
  Error,  // bytes that form no token (stray characters, invalid UTF-8, unterminated strings)
  Eof,    // zero-length, always last
};

constexpr bool is_trivia(TokenKind k) {
  return k == TokenKind::Whitespace || k == TokenKind::Newline || k == TokenKind::Comment;
}

// How a token kind is spelled in messages: "'{'", "'task'", "a number".
std::string_view describe(TokenKind kind);

// The fixed spelling of keywords and punctuation; empty for the others.
std::string_view spelling(TokenKind kind);

// Contextual words: identifiers with a fixed meaning where a step starts.
// Section V: the robot's five motor states.
inline constexpr std::string_view kMotorStates[] = {"neutral", "forward", "backward", "turn_left",
                                                    "turn_right"};
// DESIGN.md section 3: the higher-level commands written directly, with their arity.
struct CommandSpec {
  std::string_view name;
  int arity;
};
inline constexpr CommandSpec kCommands[] = {
    {"goto", 2}, {"turn_to", 1}, {"move_by", 1}, {"turn_by", 1}};

bool is_motor_state(std::string_view word);
const CommandSpec* find_command(std::string_view word);

}  // namespace spbd::syntax
