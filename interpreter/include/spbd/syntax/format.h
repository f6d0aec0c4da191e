// The formatter: one canonical layout for .task text, comments kept where they were.
#pragma once

#include <optional>
#include <string>

#include "spbd/syntax/tree.h"

namespace spbd::syntax {

// The canonical text of a tree that parsed without errors: two-space indents, one step
// per line, one blank line between tasks (and at most one wherever the user left some),
// single spaces between words, line comments kept on their line (trailing) or on a line
// of their own, LF line endings. Numbers and names stay as written. Idempotent:
// format(parse(format(t))) == format(t). Returns nullopt for a tree with Error nodes.
std::optional<std::string> format(const SyntaxTree& tree);

}  // namespace spbd::syntax
