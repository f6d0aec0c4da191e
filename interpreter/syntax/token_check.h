// Checks of single tokens, made before parsing: stray characters, bad numbers,
// unterminated strings, text that is not UTF-8.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "spbd/syntax/diagnostic.h"
#include "spbd/syntax/token.h"

namespace spbd::syntax {

// Appends a diagnostic for each bad token, up to kMaxDiagnostics in all.
// `offsets` and `kinds` are the lexer's tokens, Eof last (see tokens.h).
void check_tokens(std::string_view text, std::span<const uint32_t> offsets,
                  std::span<const TokenKind> kinds, std::vector<Diagnostic>& out);

// Is `text` a number as the language writes it: [+-] digits [. digits] [e [+-] digits]?
bool is_well_formed_number(std::string_view text);

// Offset of the first byte in `s` that is not well-formed UTF-8, or npos.
size_t find_invalid_utf8(std::string_view s);

}  // namespace spbd::syntax
