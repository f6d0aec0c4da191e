// Typed views: accessors that find children by kind; nothing is stored but the Node.
#include "spbd/syntax/views.h"

#include <charconv>
#include <cstdlib>

namespace spbd::syntax {

Span View::span() const {
  if (!n_) return {};
  const SyntaxTree& t = n_.tree();
  const NodeRecord& d = t.node_record(n_.index());
  uint32_t first = d.first_token, last = t.end_token(n_.index());
  while (first < last && (is_trivia(t.token_kind(first)) || t.token_kind(first) == TokenKind::Error)) ++first;
  while (last > first && (is_trivia(t.token_kind(last - 1)) || t.token_kind(last - 1) == TokenKind::Error)) --last;
  if (first == last) return {n_.begin(), n_.begin()};
  return {t.token_offset(first), t.token_end(last - 1)};
}

std::string_view View::token(TokenKind kind) const {
  if (!n_) return {};
  uint32_t t = n_.child_token(kind);
  return t == UINT32_MAX ? std::string_view() : n_.tree().token_text(t);
}

Span View::token_span(TokenKind kind) const {
  if (!n_) return {};
  uint32_t t = n_.child_token(kind);
  if (t == UINT32_MAX) return span();
  return {n_.tree().token_offset(t), n_.tree().token_end(t)};
}

ValueView::Kind ValueView::kind() const {
  uint32_t t = n_.first_significant_token();
  if (t == UINT32_MAX) return Kind::Name;  // an empty view: no value written
  switch (n_.tree().token_kind(t)) {
    case TokenKind::Number: return Kind::Number;
    case TokenKind::Underscore: return Kind::Any;
    default: return Kind::Name;
  }
}

std::string_view ValueView::text() const {
  if (!n_) return {};
  uint32_t t = n_.first_significant_token();
  return t == UINT32_MAX ? std::string_view() : n_.tree().token_text(t);
}

double ValueView::number() const {
  std::string_view t = text();
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  double v = 0;
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() ? v : 0.0;
}

namespace {

template <class V>
std::vector<V> child_views(Node n, NodeKind kind) {
  std::vector<V> out;
  if (!n) return out;
  for (Element e : n.children())
    if (e.is_node() && n.tree().node_kind(e.index()) == kind) out.emplace_back(Node(&n.tree(), e.index()));
  return out;
}

Node first_guard_child(Node n) {
  if (!n) return {};
  for (Node c : n.child_nodes())
    if (is_guard_kind(c.kind())) return c;
  return {};
}

}  // namespace

bool is_guard_kind(NodeKind k) {
  return k == NodeKind::Atom || k == NodeKind::AndGuard || k == NodeKind::OrGuard ||
         k == NodeKind::NotGuard || k == NodeKind::ParenGuard;
}

bool is_step_kind(NodeKind k) {
  return k == NodeKind::MotorStep || k == NodeKind::AchieveStep || k == NodeKind::CommandStep ||
         k == NodeKind::CallStep || k == NodeKind::Block;
}

std::vector<ValueView> AtomView::args() const {
  return child_views<ValueView>(n_ ? n_.child(NodeKind::ValueList) : Node(), NodeKind::Value);
}

GuardView::Kind GuardView::kind() const {
  switch (n_.kind()) {
    case NodeKind::Atom: return Kind::Atom;
    case NodeKind::AndGuard: return Kind::And;
    case NodeKind::OrGuard: return Kind::Or;
    case NodeKind::NotGuard: return Kind::Not;
    case NodeKind::ParenGuard: return Kind::Paren;
    default: return Kind::Broken;
  }
}

std::vector<GuardView> GuardView::operands() const {
  std::vector<GuardView> out;
  for (Node c : n_.child_nodes())
    if (is_guard_kind(c.kind())) out.emplace_back(c);
  return out;
}

std::vector<ValueView> ProvenanceView::pose() const {
  Node p = n_ ? n_.child(NodeKind::Pose) : Node();
  return child_views<ValueView>(p ? p.child(NodeKind::ValueList) : Node(), NodeKind::Value);
}

Span ProvenanceView::pose_span() const {
  Node p = n_ ? n_.child(NodeKind::Pose) : Node();
  return p ? View(p).span() : span();
}

std::vector<AtomView> ProvenanceView::seen() const {
  return child_views<AtomView>(n_ ? n_.child(NodeKind::Seen) : Node(), NodeKind::Atom);
}

GuardView StepView::guard() const { return GuardView(first_guard_child(n_)); }
AtomView StepView::goal() const { return AtomView(n_.child(NodeKind::Atom)); }
std::vector<AtomView> StepView::goals() const { return child_views<AtomView>(n_, NodeKind::Atom); }
std::vector<ValueView> StepView::values() const {
  return child_views<ValueView>(n_.child(NodeKind::ValueList), NodeKind::Value);
}
bool StepView::has_arg_parens() const {
  return n_.child(NodeKind::ValueList) || n_.child(NodeKind::ArgList);
}
ProvenanceView StepView::provenance() const { return ProvenanceView(n_.child(NodeKind::Provenance)); }

std::vector<ArgView> CallView::args() const {
  return child_views<ArgView>(n_.child(NodeKind::ArgList), NodeKind::Arg);
}

BlockView::Kind BlockView::block_kind() const {
  uint32_t t = n_.first_significant_token();
  if (t == UINT32_MAX) return Kind::And;  // an empty view
  switch (n_.tree().token_kind(t)) {
    case TokenKind::KwOr: return Kind::Or;
    case TokenKind::KwLoop: return Kind::Loop;
    default: return Kind::And;
  }
}

Span BlockView::keyword_span() const {
  uint32_t t = n_.first_significant_token();
  if (t == UINT32_MAX) return span();
  return {n_.tree().token_offset(t), n_.tree().token_end(t)};
}

BodyView BlockView::body() const { return BodyView(n_.child(NodeKind::Body)); }

GuardView BreakView::guard() const { return GuardView(first_guard_child(n_)); }
GuardView BranchView::guard() const { return GuardView(first_guard_child(n_)); }

StepView BranchView::handler() const {
  for (Node c : n_.child_nodes())
    if (is_step_kind(c.kind())) return StepView(c);
  return StepView();
}

std::vector<Node> BodyView::items() const {
  std::vector<Node> out;
  if (!n_) return out;
  for (Node c : n_.child_nodes())
    if (is_step_kind(c.kind()) || c.kind() == NodeKind::Break || c.kind() == NodeKind::Branch)
      out.push_back(c);
  return out;
}

uint32_t BodyView::open_offset() const { return span().begin; }

Span TaskView::name_span() const {
  uint32_t t = n_.child_token(TokenKind::Ident);
  if (t == UINT32_MAX) return span();
  return {n_.tree().token_offset(t), n_.tree().token_end(t)};
}

std::vector<ParamView> TaskView::params() const {
  return child_views<ParamView>(n_.child(NodeKind::ParamList), NodeKind::Param);
}

std::optional<std::string> TaskView::recording() const {
  uint32_t t = n_.child_token(TokenKind::String);
  if (t == UINT32_MAX) return std::nullopt;
  return unquote(n_.tree().token_text(t));
}

std::vector<TaskView> FileView::tasks() const { return child_views<TaskView>(n_, NodeKind::Task); }

std::string unquote(std::string_view q) {
  std::string out;
  if (!q.empty() && q.front() == '"') q.remove_prefix(1);
  if (!q.empty() && q.back() == '"') q.remove_suffix(1);
  for (size_t i = 0; i < q.size(); ++i) {
    if (q[i] == '\\' && i + 1 < q.size()) ++i;
    out += q[i];
  }
  return out;
}

}  // namespace spbd::syntax
