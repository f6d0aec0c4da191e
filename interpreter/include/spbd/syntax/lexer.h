// The lexer: splits text into tokens that cover it byte for byte.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "spbd/syntax/token.h"

namespace spbd::syntax {

struct Token {
  uint32_t offset;  // byte offset of the token's first byte
  TokenKind kind;
};

// Tokens of `text`, ending with an Eof token at text.size(). A token's length is the
// next token's offset minus its own. Never fails: bad bytes become Error tokens.
// Requires text.size() < 4 GiB (the caller checks).
std::vector<Token> lex(std::string_view text);

}  // namespace spbd::syntax
