// Diagnostics: what is wrong, where (file:line:col), and a caret under the place.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace spbd::syntax {

enum class Severity { Error, Warning, Note };

struct Diagnostic {
  Severity severity = Severity::Error;
  uint32_t begin = 0;  // byte range in the source text the message is about
  uint32_t end = 0;
  std::string message;
  struct Note {
    uint32_t offset;
    std::string message;
  };
  std::vector<Note> notes;  // related places, e.g. where a block was opened
};

bool has_errors(const std::vector<Diagnostic>& diagnostics);

struct LineCol {
  uint32_t line;    // 1-based
  uint32_t column;  // 1-based, in characters (UTF-8 code points; a bad byte counts as one)
};

// A file's name and text, with a line index for turning offsets into line:col.
class SourceText {
 public:
  SourceText(std::string name, std::string_view text);
  const std::string& name() const { return name_; }
  std::string_view text() const { return text_; }
  LineCol locate(uint32_t offset) const;
  // The line holding `offset`, without its line ending.
  std::string_view line_text(uint32_t line) const;

 private:
  std::string name_;
  std::string_view text_;
  std::vector<uint32_t> line_starts_;
};

// "file:3:7: error: message" followed by the source line and a caret, then the notes.
std::string render(const Diagnostic& d, const SourceText& source);
std::string render_all(const std::vector<Diagnostic>& ds, const SourceText& source);

// The closest of `candidates` to `word`, if it is close enough to suggest; else empty.
std::string_view closest_word(std::string_view word, const std::vector<std::string_view>& candidates);

}  // namespace spbd::syntax
