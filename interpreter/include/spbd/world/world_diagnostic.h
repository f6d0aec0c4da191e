// Diagnostics about world files and maps: file:line:col, message, the line and a caret.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace spbd::world {

struct WorldDiagnostic {
  enum class Severity { Error, Warning };
  static constexpr uint32_t kWholeFile = UINT32_MAX;
  Severity severity = Severity::Error;
  std::string file;                 // as the user named it, or as an include resolved it
  uint32_t offset = kWholeFile;     // byte offset in the file's text; kWholeFile for none
  std::string message;
};

// The diagnostics of one load, with the texts of the files they point into (for carets).
class WorldDiagnostics {
 public:
  void error(std::string file, uint32_t offset, std::string message);
  void warning(std::string file, uint32_t offset, std::string message);
  // Texts of the files read, so that render() can show lines and carets.
  void keep_text(const std::string& file, std::string text) { texts_[file] = std::move(text); }
  bool has_errors() const;
  const std::vector<WorldDiagnostic>& all() const { return list_; }
  // Forgets the diagnostics from the n-th on (they are said in one, instead).
  void drop_from(size_t n) { if (n < list_.size()) list_.resize(n); }
  // "file:line:col: error: message", then the line and a caret ("file: error: message"
  // for a diagnostic about a whole file).
  std::string render() const;

 private:
  std::vector<WorldDiagnostic> list_;
  std::map<std::string, std::string> texts_;
};

}  // namespace spbd::world
