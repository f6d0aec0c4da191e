// The parser: text in, a lossless tree and diagnostics out. It never throws and never fails.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "spbd/syntax/diagnostic.h"
#include "spbd/syntax/tree.h"

namespace spbd::syntax {

struct ParseResult {
  std::shared_ptr<const SyntaxTree> tree;
  std::vector<Diagnostic> diagnostics;
  bool ok() const { return !has_errors(diagnostics); }
};

// Blocks and guards nested deeper than this are reported and skipped, not parsed,
// so that no input can exhaust the stack (of the parser or of anything walking the tree).
inline constexpr int kMaxNesting = 200;
// After this many diagnostics in one file, the parser stops reporting (and says so).
inline constexpr size_t kMaxDiagnostics = 50;
// Larger texts are refused with one diagnostic (offsets in the tree are 32-bit).
inline constexpr size_t kMaxTextBytes = size_t{256} << 20;

ParseResult parse(std::string text);

}  // namespace spbd::syntax
