// Intention-capture edits: each finds its place in the lossless tree and replaces only
// the bytes it must; the replacements become one TextChange and its inverse.
#include "spbd/syntax/edit.h"

#include <algorithm>
#include <charconv>
#include <functional>
#include <memory>

#include "spbd/syntax/lexer.h"
#include "spbd/syntax/parser.h"
#include "spbd/syntax/views.h"

namespace spbd::syntax {
namespace {

// Why an edit cannot apply. Thrown deep in the search for the edit's place and caught in
// apply_edit, so that each step of the search reads as one line instead of a check.
struct Refusal {
  Diagnostic d;
  bool at_text;
};
[[noreturn]] void refuse(std::string message) { throw Refusal{{Severity::Error, 0, 0, std::move(message), {}}, false}; }
[[noreturn]] void refuse_at(Span where, std::string message) {
  throw Refusal{{Severity::Error, where.begin, where.end, std::move(message), {}}, true};
}

struct Replacement {
  uint32_t begin, end;
  std::string text;
};

std::string trimmed(std::string_view s) {
  size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  size_t e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

// Whitespace runs as one space: guards and atoms given by a person compare so.
std::string squeezed(std::string_view s) {
  std::string out;
  for (char c : trimmed(s)) {
    bool space = c == ' ' || c == '\t' || c == '\r' || c == '\n';
    if (space && !out.empty() && out.back() == ' ') continue;
    out += space ? ' ' : c;
  }
  std::string tight;  // and no space after '(' or before ')' and ','
  for (size_t i = 0; i < out.size(); ++i) {
    if (out[i] == ' ' && ((i + 1 < out.size() && (out[i + 1] == ')' || out[i + 1] == ',')) ||
                          (!tight.empty() && tight.back() == '(')))
      continue;
    tight += out[i];
  }
  return tight;
}

// Without whitespace: a guard given by a person matches the text however it is spaced.
std::string spaceless(std::string_view s) {
  std::string out;
  for (char c : s)
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') out += c;
  return out;
}

// A step's text for a one-line summary.
std::string shortened(std::string_view s) {
  std::string t = squeezed(s);
  return t.size() <= 60 ? t : t.substr(0, 57) + "...";
}

// ---- Fragments a person gives: an atom, a guard, a step ----

// The fragment inside a small task, parsed; nullptr if it is not clean.
// Does the span of the fragment's tree hold the whole fragment (nothing after it, such
// as a pose or a comment)?
bool covers(const SyntaxTree& tree, Span span, std::string_view fragment) {
  return tree.text().substr(span.begin, span.end - span.begin) == fragment;
}

std::shared_ptr<const SyntaxTree> parse_in_task(const std::string& before, std::string_view fragment,
                                                const std::string& after) {
  ParseResult r = parse(before + std::string(fragment) + after);
  return r.ok() ? r.tree : nullptr;
}

Node only_item(const std::shared_ptr<const SyntaxTree>& tree) {
  if (!tree) return {};
  auto tasks = FileView(*tree).tasks();
  if (tasks.size() != 1) return {};
  auto items = tasks[0].body().items();
  return items.size() == 1 ? items[0] : Node();
}

struct ArgPattern {
  bool number;
  double value;
  std::string text;
};
struct AtomPattern {
  std::string name;
  bool has_args = false;
  std::vector<ArgPattern> args;
  std::string text;  // as given, trimmed
};

AtomPattern atom_pattern(std::string_view given) {
  std::string text = trimmed(given);
  auto tree = parse_in_task("task t { forward until ", text, " }");
  Node item = only_item(tree);
  GuardView g = item ? StepView(item).guard() : GuardView();
  if (text.empty() || !g || g.kind() != GuardView::Kind::Atom || !covers(*tree, g.span(), text))
    refuse("'" + text + "' is not a predicate; write one as in: at(1.02, 0.00) or clear(front)");
  AtomPattern p{std::string(g.atom().name()), g.atom().has_parens(), {}, text};
  for (ValueView v : g.atom().args())
    p.args.push_back({v.kind() == ValueView::Kind::Number, v.number(), std::string(v.text())});
  return p;
}

bool matches(const AtomPattern& p, AtomView a) {
  if (a.name() != p.name) return false;
  if (!p.has_args) return true;
  auto args = a.args();
  if (args.size() != p.args.size()) return false;
  for (size_t i = 0; i < args.size(); ++i) {
    bool number = args[i].kind() == ValueView::Kind::Number;
    if (number != p.args[i].number) return false;
    if (number ? args[i].number() != p.args[i].value : args[i].text() != p.args[i].text) return false;
  }
  return true;
}

// A guard as the person wrote it, checked to be one; returned trimmed.
std::string guard_text(std::string_view given) {
  std::string text = trimmed(given);
  auto tree = parse_in_task("task t {\n  break when ", text, "\n}\n");
  Node item = only_item(tree);
  if (text.empty() || !item || item.kind() != NodeKind::Break || !covers(*tree, BreakView(item).guard().span(), text))
    refuse("'" + text + "' is not a condition; write one as in: adjacent(front) or (clear(front) and near(robot, _))");
  return text;
}

// A step as the person (or the recording) wrote it, checked to be one step.
std::string step_text(std::string_view given) {
  std::string text = trimmed(given);
  auto tree = parse_in_task("task t {\n", text, "\n}\n");
  Node item = only_item(tree);
  if (text.empty() || !item || !is_step_kind(item.kind()) || !covers(*tree, View(item).span(), text))
    refuse("'" + text + "' is not one step; write one as in: forward until movedBy(1.0)");
  return text;
}

// A name for a task or a parameter: one IDENT.
void check_name(std::string_view name, std::string_view what) {
  std::vector<Token> toks = lex(name);
  if (name.empty() || toks.size() != 2 || toks[0].kind != TokenKind::Ident)
    refuse("'" + std::string(name) + "' cannot name " + std::string(what) +
           ": a name is a letter or '_', then letters, digits and '_', and not a word of the language");
}

// "3.2" -> {3, 2}.
std::vector<int> step_path(std::string_view path) {
  std::vector<int> out;
  size_t i = 0;
  while (i <= path.size()) {
    size_t dot = path.find('.', i);
    std::string_view part = path.substr(i, dot == std::string_view::npos ? std::string_view::npos : dot - i);
    int n = 0;
    auto r = std::from_chars(part.data(), part.data() + part.size(), n);
    if (part.empty() || r.ec != std::errc() || r.ptr != part.data() + part.size() || n < 1)
      refuse("'" + std::string(path) + "' is not a step: write its number, as in 3, or 3.2 for the second "
             "step of the block that is step 3");
    out.push_back(n);
    if (dot == std::string_view::npos) break;
    i = dot + 1;
  }
  return out;
}

std::vector<Node> steps_of(BodyView body) {
  std::vector<Node> out;
  for (Node n : body.items())
    if (is_step_kind(n.kind())) out.push_back(n);
  return out;
}

// ---- The editor: finds places in one tree and collects replacements ----

class Editor {
 public:
  Editor(std::string_view text, const SyntaxTree& tree) : text_(text), tree_(tree) {
    size_t lf = text.find('\n');
    nl_ = lf != std::string_view::npos && lf > 0 && text[lf - 1] == '\r' ? "\r\n" : "\n";
  }

  std::vector<Replacement> take() { return std::move(reps_); }
  std::string summary;

  void run(const Edit& e) {
    switch (e.op) {
      case EditOp::Choose: return choose(e);
      case EditOp::Unchoose: return unchoose(e);
      case EditOp::Accept: return accept(e);
      case EditOp::SetArgs: return set_args(e);
      case EditOp::Add: return add(e);
      case EditOp::Discard: return discard(e);
      case EditOp::Insert: return insert(e);
      case EditOp::SetBreak: return set_break(e);
      case EditOp::RemoveBreak: return remove_watch(e, NodeKind::Break);
      case EditOp::AddBranch: return add_branch(e);
      case EditOp::RemoveBranch: return remove_watch(e, NodeKind::Branch);
      case EditOp::Combine: return combine(e);
      case EditOp::Parameterize: return parameterize(e);
      case EditOp::Rename: return rename(e);
      case EditOp::Motor: return motor(e);
      case EditOp::Replace: break;  // apply_edit applies it as a change
    }
  }

 private:
  // ---- finding the task, the step, the atom ----
  TaskView find_task(std::string_view name) const {
    std::vector<std::string_view> names;
    for (TaskView t : FileView(tree_).tasks()) {
      if (t.name() == name) return t;
      names.push_back(t.name());
    }
    std::string near(closest_word(name, names));
    std::string list;
    for (auto n : names) list += (list.empty() ? "" : ", ") + std::string(n);
    refuse("there is no task '" + std::string(name) + "' in this file" +
           (near.empty() ? "; its tasks are " + (list.empty() ? std::string("none") : list)
                         : "; did you mean '" + near + "'?"));
  }

  std::string where_step(const Edit& e) const { return "step " + e.step + " of '" + e.task + "'"; }

  StepView find_step(const Edit& e) const {
    TaskView task = find_task(e.task);
    if (e.step.empty()) refuse("say which step of '" + e.task + "', by its number (3, or 3.2 inside a block)");
    BodyView body = task.body();
    Node step;
    std::string path;
    for (int n : step_path(e.step)) {
      if (step) {
        if (step.kind() != NodeKind::Block)
          refuse_at(View(step).span(), "step " + path + " of '" + e.task + "' is not a block, so it has no step " + e.step);
        body = BlockView(step).body();
      }
      std::vector<Node> steps = steps_of(body);
      std::string in = path.empty() ? "task '" + e.task + "'" : "step " + path + " of '" + e.task + "'";
      path += (path.empty() ? "" : ".") + std::to_string(n);
      if (static_cast<size_t>(n) > steps.size())
        refuse_at(path.find('.') == std::string::npos ? task.name_span() : View(step).span(),
                  in + " has " + std::to_string(steps.size()) + (steps.size() == 1 ? " step" : " steps") +
                      "; there is no step " + path);
      step = steps[static_cast<size_t>(n) - 1];
    }
    return StepView(step);
  }

  // The body a break or branch watches over: the task's, or a block's.
  BodyView find_body(const Edit& e) const {
    if (e.step.empty()) return find_task(e.task).body();
    StepView s = find_step(e);
    if (s.kind() != NodeKind::Block)
      refuse_at(s.span(), where_step(e) + " is not a block; a break or branch goes on a task or a block");
    return BlockView(s.node()).body();
  }

  StepView motor_step(const Edit& e) const {
    StepView s = find_step(e);
    if (s.kind() != NodeKind::MotorStep)
      refuse_at(s.span(), where_step(e) + " is not a motor step (such as forward until movedBy(1.0)), so it has no guard to edit");
    return s;
  }

  static void atoms_in(Node n, std::vector<AtomView>& out) {
    if (!n) return;
    if (n.kind() == NodeKind::Atom) {
      out.emplace_back(n);
      return;
    }
    for (Node c : n.child_nodes())
      if (is_guard_kind(c.kind())) atoms_in(c, out);
  }
  static std::vector<AtomView> guard_atoms(StepView s) {
    std::vector<AtomView> out;
    atoms_in(s.guard().node(), out);
    return out;
  }

  // The one atom of `among` that the pattern names; empty if none; refused if several.
  static AtomView pick(const AtomPattern& p, const std::vector<AtomView>& among, Span where) {
    std::vector<AtomView> found;
    for (AtomView a : among)
      if (matches(p, a)) found.push_back(a);
    if (found.size() > 1) {
      std::string list;
      for (AtomView a : found) list += (list.empty() ? "" : ", ") + trimmed(a.node().text());
      refuse_at(where, "'" + p.text + "' could be any of " + list + "; write its arguments too");
    }
    return found.empty() ? AtomView() : found[0];
  }

  static std::string list_atoms(const std::vector<AtomView>& atoms) {
    std::string out;
    for (AtomView a : atoms) out += (out.empty() ? "" : " ") + trimmed(a.node().text());
    return out.empty() ? "nothing" : out;
  }

  // ---- text around a place ----
  uint32_t line_start(uint32_t off) const {
    size_t nl = text_.rfind('\n', off == 0 ? 0 : off - 1);
    return off == 0 || nl == std::string_view::npos ? 0 : static_cast<uint32_t>(nl + 1);
  }
  // After the line's line ending (or the end of the text).
  uint32_t next_line(uint32_t off) const {
    size_t nl = text_.find('\n', off);
    return nl == std::string_view::npos ? static_cast<uint32_t>(text_.size()) : static_cast<uint32_t>(nl + 1);
  }
  // Where the line's content ends: before its "\n" or "\r\n".
  uint32_t line_content_end(uint32_t off) const {
    size_t nl = text_.find('\n', off);
    if (nl == std::string_view::npos) return static_cast<uint32_t>(text_.size());
    return static_cast<uint32_t>(nl > 0 && text_[nl - 1] == '\r' ? nl - 1 : nl);
  }
  // The start of the comment lines right above the line at `line` (a step's own comments
  // stay with it), or `line` if there are none.
  uint32_t above_comments(uint32_t line) const {
    while (line > 0) {
      uint32_t prev = line_start(line - 1);
      std::string_view l = text_.substr(prev, line - prev);
      size_t first = l.find_first_not_of(" \t");
      if (first == std::string_view::npos || l[first] != '#') break;
      line = prev;
    }
    return line;
  }
  std::string indent_at(uint32_t off) const {
    uint32_t b = line_start(off), e = b;
    while (e < text_.size() && (text_[e] == ' ' || text_[e] == '\t')) ++e;
    return std::string(text_.substr(b, e - b));
  }
  bool starts_line(uint32_t off) const {
    for (uint32_t i = line_start(off); i < off; ++i)
      if (text_[i] != ' ' && text_[i] != '\t') return false;
    return true;
  }
  // Only spaces, ';' and a comment after `off` on its line.
  bool ends_line(uint32_t off) const {
    for (uint32_t i = off, end = line_content_end(off); i < end; ++i) {
      if (text_[i] == '#') return true;
      if (text_[i] != ' ' && text_[i] != '\t' && text_[i] != ';' && text_[i] != '\r') return false;
    }
    return true;
  }
  // The first significant token at or after `off`, and the end of the last one before it.
  uint32_t token_at(uint32_t off) const {
    uint32_t lo = 0, hi = static_cast<uint32_t>(tree_.token_count() - 1);
    while (lo < hi) {
      uint32_t mid = (lo + hi) / 2;
      if (tree_.token_offset(mid) < off) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  }
  bool significant(uint32_t t) const { return !is_trivia(tree_.token_kind(t)) && tree_.token_kind(t) != TokenKind::Eof; }
  uint32_t prev_end(uint32_t off) const {
    for (uint32_t t = token_at(off); t-- > 0;)
      if (significant(t)) return tree_.token_end(t);
    return 0;
  }
  uint32_t next_begin(uint32_t off) const {
    for (uint32_t t = token_at(off); t < tree_.token_count(); ++t)
      if (significant(t)) return tree_.token_offset(t);
    return static_cast<uint32_t>(text_.size());
  }
  TokenKind next_kind(uint32_t off) const {
    for (uint32_t t = token_at(off); t < tree_.token_count(); ++t)
      if (significant(t)) return tree_.token_kind(t);
    return TokenKind::Eof;
  }
  bool has_comment(uint32_t b, uint32_t e) const { return text_.substr(b, e - b).find('#') != std::string_view::npos; }

  // Lines of `text` after the first, indented by `indent`, with the file's line endings.
  std::string lines(std::string_view text, const std::string& indent) const {
    std::string out;
    for (char c : text) {
      if (c == '\r') continue;
      if (c == '\n') out += nl_ + indent;
      else out += c;
    }
    return out;
  }

  void replace(uint32_t b, uint32_t e, std::string text) { reps_.push_back({b, e, std::move(text)}); }
  void insert_at(uint32_t at, std::string text) { replace(at, at, std::move(text)); }

  // Removes a token or node [b, e) with the space before it, keeping any comment there.
  void remove_with_space(uint32_t b, uint32_t e) {
    uint32_t p = prev_end(b);
    if (!has_comment(p, b)) return replace(p, e, "");
    uint32_t after = e;
    while (after < text_.size() && (text_[after] == ' ' || text_[after] == '\t')) ++after;
    replace(b, after, "");
  }

  // Removes an item (step, break, branch) and its line; on a line shared with others,
  // the item and its ';'.
  void remove_item(Span s) {
    if (starts_line(s.begin) && ends_line(s.end)) return replace(line_start(s.begin), next_line(s.end), "");
    if (next_kind(s.end) == TokenKind::Semicolon) {
      uint32_t semi = next_begin(s.end);
      return replace(s.begin, next_begin(semi + 1) < line_content_end(s.end) ? next_begin(semi + 1) : semi + 1, "");
    }
    uint32_t p = prev_end(s.begin);
    if (p > 0 && text_[p - 1] == ';') return replace(prev_end(p - 1), s.end, "");
    replace(s.begin, next_begin(s.end), "");
  }

  // Puts `item` after the node spanning `after` in `body`: on a line of its own after that
  // node's line, at its indentation; or after it with '; ' when the body is on one line.
  void insert_after(Span after, const std::string& item) {
    if (starts_line(after.begin) && ends_line(after.end) && next_kind(after.end) != TokenKind::Semicolon) {
      std::string indent = indent_at(after.begin);
      uint32_t at = next_line(after.end);
      bool last_line = at == text_.size() && (at == 0 || text_[at - 1] != '\n');
      return insert_at(at, (last_line ? nl_ : "") + indent + lines(item, indent) + (last_line ? "" : nl_));
    }
    insert_at(after.end, "; " + lines(item, indent_at(after.begin)));
  }

  // Puts `item` last in `body`.
  void append_item(BodyView body, const std::string& item) {
    std::vector<Node> items = body.items();
    if (!items.empty()) return insert_after(View(items.back()).span(), item);
    uint32_t close_tok = body.node().child_token(TokenKind::RBrace);
    uint32_t open = body.span().begin;
    if (close_tok == UINT32_MAX) refuse_at(body.span(), "this body is not closed");
    uint32_t close = tree_.token_offset(close_tok);
    if (starts_line(close)) {
      std::string indent = indent_at(close) + unit_indent(close);
      return insert_at(line_start(close), indent + lines(item, indent) + nl_);
    }
    replace(open + 1, close, " " + lines(item, indent_at(open) + "  ") + " ");
  }
  std::string unit_indent(uint32_t off) const {
    return !indent_at(off).empty() && indent_at(off)[0] == '\t' ? "\t" : "  ";
  }

  // ---- guards and provenance of a step ----
  void remove_guess(StepView s) {
    ProvenanceView pv = s.provenance();
    if (!pv.guessed()) return;
    Span g = pv.guessed_span();
    remove_with_space(g.begin, g.end);
  }

  void add_to_guard(StepView s, const std::string& atom) {
    GuardView g = s.guard();
    if (!g) return insert_at(s.word_span().end, " until " + atom);
    Span gs = g.span();
    if (g.kind() == GuardView::Kind::Or) {  // 'a or b and c' would read as 'a or (b and c)'
      insert_at(gs.begin, "(");
      return insert_at(gs.end, ") and " + atom);
    }
    insert_at(gs.end, " and " + atom);
  }

  void remove_from_guard(StepView s, AtomView atom) {
    Node unit = atom.node();
    while (unit.parent().kind() == NodeKind::NotGuard || unit.parent().kind() == NodeKind::ParenGuard)
      unit = unit.parent();
    Node parent = unit.parent();
    if (parent.kind() != NodeKind::AndGuard && parent.kind() != NodeKind::OrGuard)
      return replace(s.word_span().end, View(unit).span().end, "");  // the whole guard, 'until' too
    std::vector<GuardView> ops = GuardView(parent).operands();
    Span left = ops[0].span(), right = ops[1].span();
    if (ops[1].node() == unit) replace(left.end, right.end, "");
    else replace(left.begin, right.begin, "");
  }

  void add_to_seen(StepView s, const std::string& atom) {
    ProvenanceView pv = s.provenance();
    Node seen = pv ? pv.node().child(NodeKind::Seen) : Node();
    if (!seen) return insert_at(s.span().end, " seen { " + atom + " }");
    std::vector<AtomView> atoms = pv.seen();
    if (!atoms.empty()) return insert_at(atoms.back().span().end, " " + atom);
    uint32_t open_tok = seen.child_token(TokenKind::LBrace), close_tok = seen.child_token(TokenKind::RBrace);
    uint32_t open = tree_.token_end(open_tok), close = tree_.token_offset(close_tok);
    if (has_comment(open, close)) return insert_at(open, " " + atom);
    replace(open, close, " " + atom + " ");
  }

  void remove_from_seen(StepView s, AtomView atom) {
    ProvenanceView pv = s.provenance();
    Node seen = pv.node().child(NodeKind::Seen);
    Span as = atom.span(), ss = View(seen).span();
    if (pv.seen().size() == 1 && !has_comment(ss.begin, ss.end)) return remove_with_space(ss.begin, ss.end);
    if (starts_line(as.begin) && ends_line(as.end) && !has_comment(as.end, line_content_end(as.end)))
      return replace(line_start(as.begin), next_line(as.end), "");
    remove_with_space(as.begin, as.end);
  }

  // ---- the operations ----
  void choose(const Edit& e) {
    StepView s = motor_step(e);
    AtomPattern p = atom_pattern(e.atom);
    if (pick(p, guard_atoms(s), s.span()))
      refuse_at(s.span(), where_step(e) + " already waits for " + p.text + " in its guard");
    AtomView a = pick(p, s.provenance().seen(), s.span());
    if (!a)
      refuse_at(s.span(), where_step(e) + " did not see " + p.text + "; it saw " + list_atoms(s.provenance().seen()) +
                              " (to add a predicate that was not observed, use add)");
    std::string atom = trimmed(a.node().text());
    remove_from_seen(s, a);
    remove_guess(s);
    add_to_guard(s, atom);
    summary = where_step(e) + ": chose " + atom;
  }

  void unchoose(const Edit& e) {
    StepView s = motor_step(e);
    AtomPattern p = atom_pattern(e.atom);
    AtomView a = pick(p, guard_atoms(s), s.span());
    if (!a)
      refuse_at(s.span(), where_step(e) + " does not wait for " + p.text + "; its guard has " + list_atoms(guard_atoms(s)));
    std::string atom = trimmed(a.node().text());
    remove_from_guard(s, a);
    remove_guess(s);
    if (!pick(p, s.provenance().seen(), s.span())) add_to_seen(s, atom);
    summary = where_step(e) + ": unchose " + atom;
  }

  void accept(const Edit& e) {
    StepView s = find_step(e);
    if (!s.provenance().guessed()) refuse_at(s.span(), where_step(e) + " has no guessed guard to accept");
    remove_guess(s);
    summary = where_step(e) + ": accepted the guessed guard";
  }

  void add(const Edit& e) {
    StepView s = motor_step(e);
    AtomPattern p = atom_pattern(e.atom);
    if (pick(p, guard_atoms(s), s.span())) refuse_at(s.span(), where_step(e) + " already waits for " + p.text);
    if (pick(p, s.provenance().seen(), s.span()))
      refuse_at(s.span(), where_step(e) + " saw " + p.text + ": choose it instead (choose " + e.task + " " + e.step +
                              " \"" + p.text + "\")");
    remove_guess(s);
    add_to_guard(s, p.text);
    summary = where_step(e) + ": added " + p.text;
  }

  void set_args(const Edit& e) {
    StepView s = find_step(e);
    AtomPattern p = atom_pattern(e.atom);
    std::vector<AtomView> guard = guard_atoms(s);  // an achieve's goal is its guard
    AtomView a = pick(p, guard, s.span());
    bool in_guard = static_cast<bool>(a);
    if (!a) a = pick(p, s.provenance().seen(), s.span());
    if (!a) refuse_at(s.span(), where_step(e) + " has no " + p.text + " in its guard or seen { }");
    std::string args = trimmed(e.args);
    if (args.rfind(std::string(a.name()) + "(", 0) == 0 && args.back() == ')')
      args = args.substr(a.name().size() + 1, args.size() - a.name().size() - 2);
    std::string atom = std::string(a.name()) + "(" + trimmed(args) + ")";
    AtomPattern checked = atom_pattern(atom);  // refuses arguments that are not values
    Node list = a.node().child(NodeKind::ValueList);
    if (list) replace(View(list).span().begin, View(list).span().end, atom.substr(a.name().size()));
    else insert_at(a.name_span().end, atom.substr(a.name().size()));
    if (in_guard) remove_guess(s);
    summary = where_step(e) + ": " + trimmed(a.node().text()) + " is now " + checked.text;
  }

  void discard(const Edit& e) {
    StepView s = find_step(e);
    remove_item(s.span());
    summary = where_step(e) + ": discarded " + shortened(s.node().text());
  }

  void insert(const Edit& e) {
    std::string text = step_text(e.text);
    if (e.step.empty()) refuse("say where the new step goes: the number it will have (3, or 3.2 inside a block)");
    std::vector<int> path = step_path(e.step);
    int last = path.back();
    BodyView body = find_task(e.task).body();
    if (path.size() > 1) {
      Edit parent = e;
      parent.step = e.step.substr(0, e.step.rfind('.'));
      StepView b = find_step(parent);
      if (b.kind() != NodeKind::Block) refuse_at(b.span(), "step " + parent.step + " of '" + e.task + "' is not a block");
      body = BlockView(b.node()).body();
    }
    std::vector<Node> steps = steps_of(body);
    if (static_cast<size_t>(last) > steps.size() + 1)
      refuse_at(body.span(), "there are " + std::to_string(steps.size()) + " steps there; a new step can be step 1 to " +
                                 std::to_string(steps.size() + 1));
    if (static_cast<size_t>(last) <= steps.size()) {
      Span at = View(steps[static_cast<size_t>(last) - 1]).span();
      std::string indent = indent_at(at.begin);
      if (starts_line(at.begin)) insert_at(above_comments(line_start(at.begin)), indent + lines(text, indent) + nl_);
      else insert_at(at.begin, lines(text, indent) + "; ");
    } else if (!steps.empty()) {
      insert_after(View(steps.back()).span(), text);
    } else {
      append_item(body, text);
    }
    summary = "step " + e.step + " of '" + e.task + "': inserted " + shortened(text);
  }

  static std::vector<Node> watches(BodyView body, NodeKind kind) {
    std::vector<Node> out;
    for (Node n : body.items())
      if (n.kind() == kind) out.push_back(n);
    return out;
  }
  std::string where_body(const Edit& e) const { return e.step.empty() ? "task '" + e.task + "'" : where_step(e); }

  void set_break(const Edit& e) {
    BodyView body = find_body(e);
    std::string g = guard_text(e.guard);
    if (e.negate) {
      auto tree = parse_in_task("task t { forward until ", g, " }");
      GuardView::Kind k = StepView(only_item(tree)).guard().kind();
      bool simple = k == GuardView::Kind::Atom || k == GuardView::Kind::Paren || k == GuardView::Kind::Not;
      g = "not " + (simple ? g : "(" + g + ")");
    }
    std::vector<Node> breaks = watches(body, NodeKind::Break);
    if (breaks.size() > 1)
      refuse_at(View(breaks[1]).span(), where_body(e) + " has " + std::to_string(breaks.size()) +
                                            " break conditions; remove all but one first (unbreak)");
    if (breaks.empty()) append_item(body, "break when " + g);
    else replace(BreakView(breaks[0]).guard().span().begin, BreakView(breaks[0]).guard().span().end, g);
    summary = where_body(e) + ": break when " + g;
  }

  void add_branch(const Edit& e) {
    BodyView body = find_body(e);
    std::string g = guard_text(e.guard);
    std::string handler = step_text(e.handler);
    if (handler.find('\n') != std::string::npos) refuse("the step after '->' is written on one line");
    append_item(body, "on " + g + " -> " + handler);
    summary = where_body(e) + ": on " + g + " -> " + handler;
  }

  // Removes the body's break (or branch) whose guard is `guard`, or its only one.
  void remove_watch(const Edit& e, NodeKind kind) {
    BodyView body = find_body(e);
    std::string what = kind == NodeKind::Break ? "break condition" : "branch";
    std::vector<Node> found;
    std::string list;
    for (Node n : watches(body, kind)) {
      GuardView g = kind == NodeKind::Break ? BreakView(n).guard() : BranchView(n).guard();
      list += (list.empty() ? "" : ", ") + squeezed(g.node().text());
      if (e.guard.empty() || spaceless(g.node().text()) == spaceless(e.guard)) found.push_back(n);
    }
    if (found.empty())
      refuse_at(body.span(), where_body(e) + " has no " + what + (e.guard.empty() ? "" : " on " + squeezed(e.guard)) +
                                 (list.empty() ? "" : "; it has " + list));
    if (found.size() > 1) refuse_at(body.span(), where_body(e) + " has several: " + list + "; say which by its condition");
    remove_item(View(found[0]).span());
    summary = where_body(e) + ": removed " + squeezed(found[0].text());
  }

  void combine(const Edit& e) {
    if (e.how != "and" && e.how != "or" && e.how != "loop")
      refuse("tasks are combined with 'and', 'or' or 'loop'; found '" + e.how + "'");
    if (e.tasks.empty() || (e.how != "loop" && e.tasks.size() < 2))
      refuse("'" + e.how + "' combines " + (e.how == "loop" ? "one task or more" : "two tasks or more"));
    check_new_task_name(e.name);
    TaskView last;
    for (const std::string& name : e.tasks) {
      TaskView t = find_task(name);
      for (ParamView p : t.params())
        if (!p.default_value())
          refuse_at(p.span(), "task '" + name + "' needs a value for '" + std::string(p.name()) +
                                  "', so it cannot be called without arguments; give the parameter a default first");
      if (!last || t.span().begin > last.span().begin) last = t;
    }
    std::string body, indent = e.how == "and" ? "  " : "    ";
    for (const std::string& name : e.tasks) body += nl_ + indent + name;
    std::string task = "task " + e.name + " {" +
                       (e.how == "and" ? body : nl_ + "  " + e.how + " {" + body + nl_ + "  }") + nl_ + "}";
    uint32_t end = last.span().end;
    uint32_t at = ends_line(end) ? line_content_end(end) : end;
    insert_at(at, nl_ + nl_ + task);
    std::string list;
    for (const auto& t : e.tasks) list += (list.empty() ? "" : ", ") + t;
    summary = "task '" + e.name + "': " + e.how + " of " + list;
  }

  void check_new_task_name(const std::string& name) const {
    check_name(name, "a task");
    if (is_motor_state(name) || find_command(name))
      refuse("'" + name + "' is a motor state or a command; a task named so could never be called");
    for (TaskView t : FileView(tree_).tasks())
      if (t.name() == name) refuse_at(t.name_span(), "there is already a task '" + name + "'");
  }

  // The value Parameterize turns into a parameter: the atom's (or command's, or task
  // call's) argument.
  ValueView literal(const Edit& e, StepView s) const {
    AtomPattern p = atom_pattern(e.atom);
    std::vector<ValueView> values;
    if (s.kind() == NodeKind::CommandStep && s.word() == p.name) {
      values = s.values();
    } else if (s.kind() == NodeKind::CallStep && s.word() == p.name) {
      for (ArgView a : CallView(s.node()).args()) values.push_back(a.value());
    } else {
      std::vector<AtomView> atoms = guard_atoms(s);  // an achieve's goal too
      for (AtomView a : s.provenance().seen()) atoms.push_back(a);
      AtomView a = pick(p, atoms, s.span());
      if (!a) refuse_at(s.span(), where_step(e) + " has no " + p.text);
      values = a.args();
    }
    if (values.empty()) refuse_at(s.span(), p.text + " has no arguments; there is no literal to turn into a parameter");
    if (e.arg > 0) {
      if (static_cast<size_t>(e.arg) > values.size())
        refuse_at(s.span(), p.text + " has " + std::to_string(values.size()) + " arguments; there is no argument " +
                                std::to_string(e.arg));
      ValueView v = values[static_cast<size_t>(e.arg) - 1];
      if (v.kind() == ValueView::Kind::Any) refuse_at(v.span(), "'_' means any; it cannot be a parameter's default");
      return v;
    }
    std::vector<ValueView> numbers;
    for (ValueView v : values)
      if (v.kind() == ValueView::Kind::Number) numbers.push_back(v);
    if (numbers.size() != 1)
      refuse_at(s.span(), p.text + " has " + std::to_string(numbers.size()) +
                              " numbers; say which argument becomes the parameter (1, 2, ...)");
    return numbers[0];
  }

  static void names_in(Node n, std::string_view name, bool& used) {
    if (n.kind() == NodeKind::Value && ValueView(n).kind() == ValueView::Kind::Name && ValueView(n).text() == name)
      used = true;
    for (Node c : n.child_nodes()) names_in(c, name, used);
  }

  void parameterize(const Edit& e) {
    StepView s = find_step(e);
    ValueView v = literal(e, s);
    TaskView t = find_task(e.task);
    check_name(e.name, "a parameter");
    for (ParamView p : t.params())
      if (p.name() == e.name) refuse_at(p.span(), "task '" + e.task + "' already has a parameter '" + e.name + "'");
    bool used = false;
    names_in(t.body().node(), e.name, used);
    if (used)
      refuse_at(t.name_span(), "'" + e.name + "' already stands for something in task '" + e.task +
                                   "' (a symbol or an object); choose another name");
    std::string param = e.name + " = " + std::string(v.text());
    replace(v.span().begin, v.span().end, e.name);
    Node list = t.node().child(NodeKind::ParamList);
    std::vector<ParamView> params = t.params();
    if (!list) insert_at(t.name_span().end, "(" + param + ")");
    else if (params.empty()) insert_at(View(list).span().begin + 1, param);
    else insert_at(params.back().span().end, ", " + param);
    summary = "task '" + e.task + "': " + std::string(v.text()) + " of step " + e.step + " is now parameter " + param;
  }

  static void calls_of(Node n, std::string_view name, std::vector<Span>& out) {
    if (n.kind() == NodeKind::CallStep && StepView(n).word() == name) out.push_back(StepView(n).word_span());
    for (Node c : n.child_nodes()) calls_of(c, name, out);
  }

  void rename(const Edit& e) {
    TaskView t = find_task(e.task);
    check_new_task_name(e.name);
    replace(t.name_span().begin, t.name_span().end, e.name);
    std::vector<Span> calls;
    calls_of(tree_.root(), e.task, calls);
    for (Span c : calls) replace(c.begin, c.end, e.name);
    summary = "task '" + e.task + "' is now '" + e.name + "', and " + std::to_string(calls.size()) +
              (calls.size() == 1 ? " call" : " calls") + " of it";
  }

  // A goal the compiler guessed from a stop at a pointed place ('achieve at(x, y)') when
  // the user meant the run that ended there: the step becomes that motor state, waiting
  // for nothing yet, and the goal joins what was seen, so that the guard is chosen among
  // the observations (movedBy of the run) as for any motor step.
  void motor(const Edit& e) {
    StepView s = find_step(e);
    if (s.kind() != NodeKind::AchieveStep)
      refuse_at(s.span(), where_step(e) + " is not a goal step (achieve ...); only a goal is turned into a motor state");
    if (!is_motor_state(e.name))
      refuse("'" + e.name + "' is not a motor state; the motor states are forward, backward, turn_left, turn_right and neutral");
    if (s.goals().size() > 1)
      refuse_at(s.span(), where_step(e) + " achieves a place and a heading together; only a single goal is turned into a motor state");
    AtomView goal = s.goal();
    std::string atom = trimmed(goal.node().text());
    replace(s.word_span().begin, goal.span().end, e.name);
    remove_guess(s);  // a motor step without a guard has no guess to mark
    add_to_seen(s, atom);
    summary = where_step(e) + ": " + e.name + " instead of achieve " + atom + " (" + atom + " is seen)";
  }

  std::string_view text_;
  const SyntaxTree& tree_;
  std::string nl_;
  std::vector<Replacement> reps_;
};

// The smallest single change between two texts: their common prefix and suffix stay.
TextChange difference(std::string_view before, std::string_view after) {
  size_t pre = 0, n = std::min(before.size(), after.size());
  while (pre < n && before[pre] == after[pre]) ++pre;
  size_t suf = 0;
  while (suf < n - pre && before[before.size() - 1 - suf] == after[after.size() - 1 - suf]) ++suf;
  return {static_cast<uint32_t>(pre), std::string(before.substr(pre, before.size() - pre - suf)),
          std::string(after.substr(pre, after.size() - pre - suf))};
}

EditOutcome refused(Diagnostic d, bool at_text) {
  EditOutcome o;
  o.error = std::move(d);
  o.at_text = at_text;
  return o;
}

// The text after the replacements, checked to parse cleanly.
EditOutcome finish(std::string_view text, std::vector<Replacement> reps, std::string summary) {
  if (reps.empty()) return refused({Severity::Error, 0, 0, "this edit changes nothing", {}}, false);
  // By place; an insertion before a removal that begins where it is.
  std::sort(reps.begin(), reps.end(), [](const Replacement& a, const Replacement& b) {
    return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
  });
  std::string out;
  out.reserve(text.size() + 256);  // one allocation for a text of any size
  uint32_t at = 0;
  for (const Replacement& r : reps) {
    if (r.begin < at) return refused({Severity::Error, r.begin, r.begin, "this edit would change one place twice (a bug in spbd: please report it)", {}}, true);
    out.append(text.substr(at, r.begin - at));
    out += r.text;
    at = r.end;
  }
  out.append(text.substr(at));
  ParseResult check = parse(out);
  if (!check.ok())
    return refused({Severity::Error, 0, 0,
                    "this edit would leave a syntax error (" + check.diagnostics[0].message +
                        "), so it was not made (a bug in spbd: please report it)",
                    {}},
                   false);
  EditOutcome o;
  TextChange change = difference(text, out);
  o.result = EditResult{std::move(out), change, change.inverse(), std::move(summary)};
  return o;
}

}  // namespace

EditOutcome apply_change(std::string_view text, const TextChange& c) {
  if (c.offset > text.size() || text.substr(c.offset, c.removed.size()) != c.removed)
    return refused({Severity::Error, std::min<uint32_t>(c.offset, static_cast<uint32_t>(text.size())),
                    std::min<uint32_t>(c.offset, static_cast<uint32_t>(text.size())),
                    "the text has changed since this change was made: it does not hold what the change replaces here",
                    {}},
                   c.offset <= text.size());
  std::string out(text.substr(0, c.offset));
  out += c.inserted;
  out.append(text.substr(c.offset + c.removed.size()));
  EditOutcome o;
  TextChange change = difference(text, out);
  o.result = EditResult{std::move(out), change, change.inverse(), "replaced " + std::to_string(c.removed.size()) +
                                                                      " bytes at offset " + std::to_string(c.offset)};
  return o;
}

Edit replace_edit(const TextChange& c) {
  Edit e;
  e.op = EditOp::Replace;
  e.offset = c.offset;
  e.old_text = c.removed;
  e.new_text = c.inserted;
  return e;
}

EditOutcome apply_edit(std::string_view text, const Edit& edit) {
  if (edit.op == EditOp::Replace) return apply_change(text, {edit.offset, edit.old_text, edit.new_text});
  ParseResult parsed = parse(std::string(text));
  if (!parsed.ok()) {
    for (Diagnostic d : parsed.diagnostics) {
      if (d.severity != Severity::Error) continue;
      d.notes.push_back({d.begin, "an edit needs text without syntax errors: fix this first"});
      return refused(d, true);
    }
  }
  try {
    Editor editor(text, *parsed.tree);
    editor.run(edit);
    return finish(text, editor.take(), editor.summary);
  } catch (const Refusal& r) {
    return refused(r.d, r.at_text);
  }
}

}  // namespace spbd::syntax
