// The lexer's output as the tree keeps it: token offsets and kinds in two arrays.
#pragma once

#include <cstdint>
#include <string_view>

#include "spbd/syntax/pod_array.h"
#include "spbd/syntax/token.h"

namespace spbd::syntax {

struct TokenArrays {
  PodArray<uint32_t> offsets;
  PodArray<TokenKind> kinds;
};

// Lexes `text` (shorter than 4 GiB, followed by a '\0' byte as a std::string's is) into
// `out`, as lex() does. Returns whether a token may
// need a diagnostic from check_tokens (an Error token, a malformed number, an unclosed
// string, a byte >= 0x80 in a string or comment): plain ASCII text skips that second pass.
bool lex_into(std::string_view text, TokenArrays& out);

}  // namespace spbd::syntax
