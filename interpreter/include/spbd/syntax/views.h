// Typed views over the lossless tree: File, Task, Param, Step, Guard, Atom, Block, Break,
// Branch, Provenance. A view is a Node plus accessors; a missing part gives an empty view.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "spbd/syntax/tree.h"

namespace spbd::syntax {

// Byte range of a node without its leading and trailing trivia: what a diagnostic points at.
struct Span {
  uint32_t begin = 0;
  uint32_t end = 0;
};

class View {
 public:
  View() = default;
  explicit View(Node n) : n_(n) {}
  explicit operator bool() const { return static_cast<bool>(n_); }
  Node node() const { return n_; }
  Span span() const;

 protected:
  // Text of the first child token of that kind, or empty.
  std::string_view token(TokenKind kind) const;
  Span token_span(TokenKind kind) const;
  Node n_;
};

class ValueView : public View {
 public:
  using View::View;
  enum class Kind { Number, Name, Any };
  Kind kind() const;
  std::string_view text() const;
  double number() const;  // for Kind::Number
};

class AtomView : public View {
 public:
  using View::View;
  std::string_view name() const { return token(TokenKind::Ident); }
  Span name_span() const { return token_span(TokenKind::Ident); }
  std::vector<ValueView> args() const;
  bool has_parens() const { return static_cast<bool>(n_.child(NodeKind::ValueList)); }
};

class GuardView : public View {
 public:
  using View::View;
  enum class Kind { Atom, And, Or, Not, Paren, Broken };
  Kind kind() const;
  std::vector<GuardView> operands() const;  // And, Or: two; Not, Paren: one
  AtomView atom() const { return AtomView(n_); }
};

class ProvenanceView : public View {
 public:
  using View::View;
  bool has_pose() const { return static_cast<bool>(n_.child(NodeKind::Pose)); }
  std::vector<ValueView> pose() const;  // x, y, angle (as written)
  Span pose_span() const;
  // 'guessed': the step's guard (or goal) is spbd's guess of the intention, not yet the
  // user's choice.
  bool guessed() const { return n_ && n_.child_token(TokenKind::KwGuessed) != UINT32_MAX; }
  Span guessed_span() const { return token_span(TokenKind::KwGuessed); }
  std::vector<AtomView> seen() const;
};

class BodyView;

class StepView : public View {
 public:
  using View::View;
  NodeKind kind() const { return n_.kind(); }
  // The word that starts the step: the motor state, command or task called.
  std::string_view word() const { return token(TokenKind::Ident); }
  Span word_span() const { return token_span(TokenKind::Ident); }
  GuardView guard() const;                  // MotorStep: the 'until' guard
  AtomView goal() const;                    // AchieveStep: its first atom
  std::vector<AtomView> goals() const;      // AchieveStep: all of them (achieve A and B)
  std::vector<ValueView> values() const;    // CommandStep: its arguments
  bool has_arg_parens() const;              // CommandStep / CallStep: '(' written
  ProvenanceView provenance() const;        // MotorStep, AchieveStep, CommandStep
};

class ArgView : public View {
 public:
  using View::View;
  std::string_view name() const { return token(TokenKind::Ident); }  // empty if positional
  Span name_span() const { return token_span(TokenKind::Ident); }
  ValueView value() const { return ValueView(n_.child(NodeKind::Value)); }
};

class CallView : public StepView {
 public:
  using StepView::StepView;
  std::vector<ArgView> args() const;
};

class BlockView : public StepView {
 public:
  using StepView::StepView;
  enum class Kind { And, Or, Loop };
  Kind block_kind() const;
  Span keyword_span() const;
  ValueView count() const { return ValueView(n_.child(NodeKind::Value)); }
  BodyView body() const;
};

class BreakView : public View {
 public:
  using View::View;
  GuardView guard() const;
};

class BranchView : public View {
 public:
  using View::View;
  GuardView guard() const;
  StepView handler() const;  // the step after '->'
};

class BodyView : public View {
 public:
  using View::View;
  // Steps, breaks and branches in order (Error nodes left out).
  std::vector<Node> items() const;
  uint32_t open_offset() const;
};

class ParamView : public View {
 public:
  using View::View;
  std::string_view name() const { return token(TokenKind::Ident); }
  Span name_span() const { return token_span(TokenKind::Ident); }
  ValueView default_value() const { return ValueView(n_.child(NodeKind::Value)); }
};

class TaskView : public View {
 public:
  using View::View;
  std::string_view name() const { return token(TokenKind::Ident); }
  Span name_span() const;
  std::vector<ParamView> params() const;
  // The recording named by 'from "..."', unquoted; nullopt if none.
  std::optional<std::string> recording() const;
  BodyView body() const { return BodyView(n_.child(NodeKind::Body)); }
};

class FileView : public View {
 public:
  using View::View;
  explicit FileView(const SyntaxTree& tree) : View(tree.root()) {}
  std::vector<TaskView> tasks() const;
};

// The guard node kinds, for walking guards generically.
bool is_guard_kind(NodeKind k);
bool is_step_kind(NodeKind k);

// The text of a quoted string token with its escapes resolved.
std::string unquote(std::string_view quoted);

}  // namespace spbd::syntax
