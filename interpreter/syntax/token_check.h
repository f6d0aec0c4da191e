// Checks of single tokens, made before parsing: stray characters, bad numbers,
// unterminated strings, text that is not UTF-8.
#pragma once

#include <string_view>
#include <vector>

#include "spbd/syntax/diagnostic.h"
#include "spbd/syntax/lexer.h"

namespace spbd::syntax {

// Appends a diagnostic for each bad token, up to kMaxDiagnostics in all.
void check_tokens(std::string_view text, const std::vector<Token>& tokens,
                  std::vector<Diagnostic>& out);

// Is `text` a number as the language writes it: [+-] digits [. digits] [e [+-] digits]?
bool is_well_formed_number(std::string_view text);

// Offset of the first byte in `s` that is not well-formed UTF-8, or npos.
size_t find_invalid_utf8(std::string_view s);

}  // namespace spbd::syntax
