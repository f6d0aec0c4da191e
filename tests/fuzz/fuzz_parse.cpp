// libFuzzer target for the syntax module: any bytes must parse losslessly, render their
// diagnostics, survive every typed view, (when clean) format idempotently, and survive
// edits whose undo restores the bytes.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "spbd/syntax/diagnostic.h"
#include "spbd/syntax/edit.h"
#include "spbd/syntax/format.h"
#include "spbd/syntax/parser.h"
#include "spbd/syntax/tree.h"
#include "spbd/syntax/views.h"

namespace {

using namespace spbd::syntax;

void check(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz_parse: check failed: %s\n", what);
  std::abort();
}

struct SignificantToken {
  TokenKind kind;
  std::string_view text;
  bool operator==(const SignificantToken&) const = default;
};

// The empty '()' after a task call says nothing; the formatter drops it.
bool is_empty_call_paren(const SyntaxTree& t, uint32_t parent, TokenKind k) {
  if (k != TokenKind::LParen && k != TokenKind::RParen) return false;
  if (t.node_data(parent).kind != NodeKind::ArgList) return false;
  return !Node(&t, parent).child(NodeKind::Arg);
}

// The tokens the formatter must keep, in order: all but trivia, ';' and empty call parens.
std::vector<SignificantToken> significant_tokens(const SyntaxTree& t) {
  std::vector<SignificantToken> out;
  struct Frame {
    uint32_t node;
    size_t next;
  };
  std::vector<Frame> stack{{t.root().index(), 0}};
  while (!stack.empty()) {
    Frame& f = stack.back();
    auto kids = t.children_of(f.node);
    if (f.next == kids.size()) {
      stack.pop_back();
      continue;
    }
    Element e = kids[f.next++];
    if (e.is_node()) {
      stack.push_back({e.index(), 0});
      continue;
    }
    TokenKind k = t.token_kind(e.index());
    if (is_trivia(k) || k == TokenKind::Eof || k == TokenKind::Semicolon) continue;
    if (is_empty_call_paren(t, f.node, k)) continue;
    out.push_back({k, t.token_text(e.index())});
  }
  return out;
}

void check_span(const SyntaxTree& t, Span s) {
  check(s.begin <= s.end && s.end <= t.text().size(), "a view's span lies inside the text");
}

void touch_values(const SyntaxTree& t, const std::vector<ValueView>& values) {
  for (const ValueView& v : values) {
    check_span(t, v.span());
    (void)v.kind();
    (void)v.text();
    (void)v.number();
  }
}

void touch_atom(const SyntaxTree& t, AtomView a) {
  check_span(t, a.name_span());
  (void)a.name();
  (void)a.has_parens();
  touch_values(t, a.args());
}

void touch_guard(const SyntaxTree& t, GuardView g) {
  (void)g.kind();
  check_span(t, g.span());
  for (GuardView o : g.operands()) (void)o.kind();
  if (g.kind() == GuardView::Kind::Atom) touch_atom(t, g.atom());
}

void touch_step(const SyntaxTree& t, StepView s) {
  (void)s.kind();
  (void)s.word();
  check_span(t, s.word_span());
  touch_guard(t, s.guard());
  touch_atom(t, s.goal());
  touch_values(t, s.values());
  (void)s.has_arg_parens();
  ProvenanceView p = s.provenance();
  (void)p.has_pose();
  touch_values(t, p.pose());
  check_span(t, p.pose_span());
  (void)p.guessed();
  check_span(t, p.guessed_span());
  for (AtomView a : p.seen()) touch_atom(t, a);
  for (ArgView a : CallView(s.node()).args()) {
    (void)a.name();
    check_span(t, a.name_span());
    if (a.value()) touch_values(t, {a.value()});
  }
  BlockView b(s.node());
  (void)b.block_kind();
  check_span(t, b.keyword_span());
  if (b.count()) touch_values(t, {b.count()});
  (void)b.body().items();
}

// Every typed view over every node of its kind: none may crash or point outside the text.
void touch_views(const SyntaxTree& t) {
  for (uint32_t i = 0; i < t.node_count(); ++i) {
    Node n(&t, i);
    NodeKind k = n.kind();
    if (is_step_kind(k)) touch_step(t, StepView(n));
    if (is_guard_kind(k)) touch_guard(t, GuardView(n));
    if (k == NodeKind::Break) touch_guard(t, BreakView(n).guard());
    if (k == NodeKind::Branch) {
      touch_guard(t, BranchView(n).guard());
      if (StepView h = BranchView(n).handler()) touch_step(t, h);
    }
    if (k == NodeKind::Body) (void)BodyView(n).open_offset();
  }
  for (TaskView task : FileView(t).tasks()) {
    (void)task.name();
    check_span(t, task.name_span());
    (void)task.recording();
    for (ParamView p : task.params()) {
      (void)p.name();
      if (p.default_value()) touch_values(t, {p.default_value()});
    }
    (void)task.body().items();
  }
}

// The tree's shape: a node's children cover its tokens exactly and in order, each child
// knows its parent, and the whole costs memory in proportion to the text.
void check_structure(const SyntaxTree& t) {
  for (uint32_t i = 0; i < t.node_count(); ++i) {
    const NodeData& d = t.node_data(i);
    uint32_t next = d.first_token;
    for (Element e : t.children_of(i)) {
      if (!e.is_node()) {
        check(e.index() == next++, "a node's tokens are its children's, in order");
        continue;
      }
      const NodeData& c = t.node_data(e.index());
      check(c.first_token == next && c.first_token <= c.end_token, "child nodes follow in order");
      check(Node(&t, e.index()).parent() == Node(&t, i), "a child knows its parent");
      next = c.end_token;
    }
    check(next == d.end_token, "a node ends with its last child");
    Node n(&t, i);
    check(n.text().size() == n.end() - n.begin(), "a node's text is its byte range");
  }
  check(!t.root().parent(), "the root has no parent");
  check(t.root().text() == t.text(), "the root covers the whole text");
  check(t.memory_bytes() <= 64 * t.text().size() + 4096, "memory in proportion to the text");
  check(!dump(t).empty(), "the dump says something");
}

void check_diagnostics(const ParseResult& r, std::string_view text) {
  check(r.diagnostics.size() <= kMaxDiagnostics + 1, "diagnostics are capped");
  for (const Diagnostic& d : r.diagnostics) {
    check(d.begin <= d.end && d.end <= text.size(), "a diagnostic lies inside the text");
    check(!d.message.empty(), "a diagnostic says something");
  }
  SourceText source("input.task", text);
  std::string rendered = render_all(r.diagnostics, source);
  check(r.diagnostics.empty() || rendered.rfind("input.task:", 0) == 0, "rendering names the file");
}

// A clean file formats; the result parses clean, formats to itself, and keeps every
// significant token. A broken file may be refused, but output, if any, is a fixed point.
void check_format(const ParseResult& r) {
  std::optional<std::string> once = format(*r.tree);
  if (!r.ok() && !once) return;
  check(once.has_value(), "a clean file formats");
  ParseResult again = parse(*once);
  std::optional<std::string> twice = format(*again.tree);
  check(twice.has_value() && *twice == *once, "formatting is idempotent");
  if (!r.ok()) return;
  check(again.ok(), "formatted text parses clean");
  check(significant_tokens(*r.tree) == significant_tokens(*again.tree),
        "formatting keeps the significant tokens");
}

// An edit either is refused with a message, or gives text that parses clean, that its
// change turns the old text into, and that its undo turns back, byte for byte. On text
// with syntax errors, every edit is refused.
void check_edit(const ParseResult& r, std::string_view text, const Edit& e) {
  EditOutcome o = apply_edit(text, e);
  if (!r.ok()) check(!o.ok(), "an edit of text with syntax errors is refused");
  if (!o.ok()) return check(!o.error.message.empty(), "a refused edit says why");
  const EditResult& res = *o.result;
  check(parse(res.text).ok(), "an edit's result parses clean");
  std::string redone = std::string(text.substr(0, res.change.offset)) + res.change.inserted +
                       std::string(text.substr(res.change.offset + res.change.removed.size()));
  check(redone == res.text, "the change is what the edit did");
  EditOutcome undone = apply_change(res.text, res.undo);
  check(undone.ok() && undone.result->text == text, "undo restores the bytes");
}

Edit fuzz_edit(EditOp op, std::string task, std::string step) {
  Edit e;
  e.op = op;
  e.task = std::move(task);
  e.step = std::move(step);
  return e;
}

// A few edits of every kind at the first tasks and steps (a bounded number per input).
void check_edits(const ParseResult& r, std::string_view text) {
  std::vector<TaskView> tasks = FileView(*r.tree).tasks();
  if (!r.ok()) return check_edit(r, text, fuzz_edit(EditOp::Discard, tasks.empty() ? "t" : std::string(tasks[0].name()), "1"));
  for (size_t ti = 0; ti < tasks.size() && ti < 3; ++ti) {
    std::string name(tasks[ti].name());
    std::vector<std::string> paths;
    size_t n = 0;
    for (Node item : tasks[ti].body().items()) {
      if (!is_step_kind(item.kind()) || ++n > 6) continue;
      paths.push_back(std::to_string(n));
      if (item.kind() == NodeKind::Block && !BlockView(item).body().items().empty()) paths.push_back(std::to_string(n) + ".1");
    }
    for (const std::string& path : paths) {
      for (EditOp op : {EditOp::Discard, EditOp::Accept}) check_edit(r, text, fuzz_edit(op, name, path));
      Edit insert = fuzz_edit(EditOp::Insert, name, path);
      insert.text = "neutral until clear(front)";
      check_edit(r, text, insert);
      Edit atom = fuzz_edit(EditOp::Unchoose, name, path);
      atom.atom = "clear";
      check_edit(r, text, atom);
      atom.op = EditOp::Choose;
      check_edit(r, text, atom);
      atom.op = EditOp::Add;
      atom.atom = "adjacent(front)";
      check_edit(r, text, atom);
      Edit motor = fuzz_edit(EditOp::Motor, name, path);
      motor.name = "forward";
      check_edit(r, text, motor);
      Edit param = fuzz_edit(EditOp::Parameterize, name, path);
      param.atom = "movedBy", param.name = "fuzz_d";
      check_edit(r, text, param);
    }
    Edit brk = fuzz_edit(EditOp::SetBreak, name, "");
    brk.guard = "adjacent(front) or clear(back)";
    brk.negate = ti % 2 == 1;
    check_edit(r, text, brk);
    check_edit(r, text, fuzz_edit(EditOp::RemoveBreak, name, ""));
    Edit branch = fuzz_edit(EditOp::AddBranch, name, "");
    branch.guard = "adjacent(front)", branch.handler = "neutral";
    check_edit(r, text, branch);
    Edit rename = fuzz_edit(EditOp::Rename, name, "");
    rename.name = "fuzz_renamed";
    check_edit(r, text, rename);
    Edit combine = fuzz_edit(EditOp::Combine, "", "");
    combine.how = "loop", combine.name = "fuzz_loop", combine.tasks = {name};
    check_edit(r, text, combine);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  ParseResult r = parse(text);
  check(print(*r.tree) == text, "print(parse(text)) == text");
  check_structure(*r.tree);
  check_diagnostics(r, text);
  touch_views(*r.tree);
  check_format(r);
  check_edits(r, text);
  return 0;
}
