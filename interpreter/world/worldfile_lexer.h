// The tokens of a Stage worldfile, as Stage's worldfile.cc splits them.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "world/worldfile_report.h"

namespace spbd::world {

enum class WfTokenKind : uint8_t {
  Word,        // a letter, then letters, digits and . - _ [ ]   (so point[3] is one word)
  Number,      // + - . and digits (checked by the parser: Stage takes what atof takes)
  String,      // "..." on one line, no escapes
  Open,        // (
  Close,       // )
  OpenTuple,   // [
  CloseTuple,  // ]
  Newline,     // \n, \r or \r\n; comments (# to the end of the line) and blanks are dropped
  End,         // always the last token
};

struct WfToken {
  WfTokenKind kind = WfTokenKind::End;
  uint32_t offset = 0;  // byte offset in the file's text
  uint32_t length = 0;  // bytes, quotes included
};

// The text of a token; for a string, without its quotes.
std::string_view token_text(std::string_view text, const WfToken& token);

// Splits `text` into tokens; bad bytes, unterminated strings and binary data are reported.
std::vector<WfToken> lex_worldfile(std::string_view text, WfFileReport& report);

}  // namespace spbd::world
