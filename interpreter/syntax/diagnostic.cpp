// Diagnostics: locating offsets, rendering with a caret, suggesting near words.
#include "spbd/syntax/diagnostic.h"

#include <algorithm>
#include <cstring>

#include "syntax/token_check.h"

namespace spbd::syntax {

bool has_errors(const std::vector<Diagnostic>& diagnostics) {
  return std::any_of(diagnostics.begin(), diagnostics.end(),
                     [](const Diagnostic& d) { return d.severity == Severity::Error; });
}

SourceText::SourceText(std::string name, std::string_view text)
    : name_(std::move(name)), text_(text) {
  line_starts_.push_back(0);
  for (size_t i = text.find('\n'); i != std::string_view::npos; i = text.find('\n', i + 1))
    line_starts_.push_back(static_cast<uint32_t>(i + 1));
}

namespace {

// Bytes in the character at s[i]: a well-formed UTF-8 sequence, or one bad byte (a stray
// continuation byte included), which is shown as '?' and so takes a column too.
size_t char_length(std::string_view s, size_t i) {
  unsigned char c = static_cast<unsigned char>(s[i]);
  if (c < 0x80) return 1;
  size_t len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : 2;
  if (c < 0xC2 || c > 0xF4 || i + len > s.size()) return 1;
  return find_invalid_utf8(s.substr(i, len)) == std::string_view::npos ? len : 1;
}

bool eight_ascii_bytes(const char* p) {
  uint64_t w;
  std::memcpy(&w, p, sizeof w);
  return (w & 0x8080808080808080u) == 0;
}

// Characters in text[begin, end), eight at a time where they are ASCII (lines may be long).
uint32_t count_chars(std::string_view text, uint32_t begin, uint32_t end) {
  uint32_t n = 0;
  for (size_t i = begin; i < end; ++n) {
    if (i + 8 <= end && eight_ascii_bytes(text.data() + i)) i += 8, n += 7;
    else i += char_length(text, i);
  }
  return n;
}

}  // namespace

LineCol SourceText::locate(uint32_t offset) const {
  offset = std::min<uint32_t>(offset, static_cast<uint32_t>(text_.size()));
  auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  uint32_t line = static_cast<uint32_t>(it - line_starts_.begin());
  uint32_t start = line_starts_[line - 1];
  return {line, count_chars(text_, start, offset) + 1};
}

std::string_view SourceText::line_text(uint32_t line) const {
  if (line == 0 || line > line_starts_.size()) return {};
  uint32_t start = line_starts_[line - 1];
  size_t end = line < line_starts_.size() ? line_starts_[line] - 1 : text_.size();
  std::string_view s = text_.substr(start, end - start);
  if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
  return s;
}

namespace {

constexpr uint32_t kShownColumns = 100;  // long lines are shown as a window around the caret

// The source line as it is safe to print: one column per character, control bytes and
// bytes that are not UTF-8 shown as '?'.
std::string printable(std::string_view line) {
  std::string out;
  out.reserve(line.size());
  for (size_t i = 0, len; i < line.size(); i += len) {
    len = char_length(line, i);
    unsigned char c = static_cast<unsigned char>(line[i]);
    if (len > 1) out.append(line.substr(i, len));  // a well-formed multi-byte character
    else if (c == '\t' || (c >= 0x20 && c < 0x7F)) out += static_cast<char>(c);
    else out += '?';
  }
  return out;
}

// Byte offset in `line` of character column `col` (1-based).
size_t byte_of_column(std::string_view line, uint32_t col) {
  size_t i = 0;
  for (uint32_t n = 1; n < col && i < line.size(); ++n) {
    if (n + 8 <= col && i + 8 <= line.size() && eight_ascii_bytes(line.data() + i)) i += 8, n += 7;
    else i += char_length(line, i);
  }
  return std::min(i, line.size());
}

std::string caret_lines(const SourceText& src, LineCol at, uint32_t width) {
  std::string_view line = src.line_text(at.line);
  uint32_t first_col = 1;
  std::string prefix, suffix;
  if (at.column > kShownColumns) {
    first_col = at.column - kShownColumns / 2;
    prefix = "...";
  }
  size_t from = byte_of_column(line, first_col);
  size_t to = byte_of_column(line, first_col + kShownColumns);
  if (to < line.size()) suffix = "...";
  std::string shown = printable(line.substr(from, to - from));
  std::string caret(prefix.size(), ' ');
  uint32_t col = first_col;
  for (size_t i = from; i < line.size() && col < at.column; i += char_length(line, i), ++col)
    caret += line[i] == '\t' ? '\t' : ' ';
  caret += '^';
  // The underline stops where the shown part of the line does.
  uint32_t room = first_col + kShownColumns - std::min(at.column, first_col + kShownColumns - 1);
  if (width > 1) caret.append(std::min(width, room) - 1, '~');
  return "  " + prefix + shown + suffix + "\n  " + caret + "\n";
}

std::string_view severity_name(Severity s) {
  switch (s) {
    case Severity::Error: return "error";
    case Severity::Warning: return "warning";
    case Severity::Note: return "note";
  }
  return "error";
}

std::string location(const SourceText& src, LineCol at) {
  return src.name() + ":" + std::to_string(at.line) + ":" + std::to_string(at.column);
}

}  // namespace

std::string render(const Diagnostic& d, const SourceText& src) {
  LineCol at = src.locate(d.begin);
  LineCol stop = src.locate(std::max(d.begin, d.end));
  uint32_t width = stop.line == at.line && stop.column > at.column ? stop.column - at.column : 1;
  std::string out = location(src, at) + ": " + std::string(severity_name(d.severity)) + ": " +
                    d.message + "\n" + caret_lines(src, at, width);
  for (const auto& n : d.notes)
    out += location(src, src.locate(n.offset)) + ": note: " + n.message + "\n";
  return out;
}

std::string render_all(const std::vector<Diagnostic>& ds, const SourceText& source) {
  std::string out;
  for (const auto& d : ds) out += render(d, source);
  return out;
}

namespace {

size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t up = row[j];
      bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                  std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string_view closest_word(std::string_view word, const std::vector<std::string_view>& candidates) {
  if (word.size() > 64) return {};
  std::string_view best;
  size_t best_d = SIZE_MAX;
  for (auto c : candidates) {
    size_t d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  size_t allowed = std::max<size_t>(1, std::min(word.size(), best.size()) / 3);
  return best_d <= allowed ? best : std::string_view();
}

}  // namespace spbd::syntax
