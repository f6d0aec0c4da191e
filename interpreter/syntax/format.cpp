// The formatter: walks the tree's tokens in order and decides the space before each.
#include "spbd/syntax/format.h"

#include "spbd/syntax/views.h"

namespace spbd::syntax {
namespace {

using K = TokenKind;

// The lexer's rule (token_check.cpp): a string is closed by a '"' that no backslash escapes.
// An unclosed one ends at its line's end; written on one line with what follows, it would
// take that in, so text holding one is refused like text with Error nodes.
bool is_closed_string(std::string_view s) {
  for (size_t i = 1; i < s.size(); ++i) {
    if (s[i] == '\\') ++i;
    else if (s[i] == '"') return i + 1 == s.size();
  }
  return false;
}

class Formatter {
 public:
  // The output is about as long as the input: reserved once, instead of grown by doubling
  // (copies, and fresh pages each time).
  explicit Formatter(const SyntaxTree& t) : t_(t) { out_.reserve(t.text().size() + t.text().size() / 8 + 16); }

  bool run() {
    walk(t_.root());
    if (!out_.empty()) out_ += '\n';
    return ok_;
  }
  std::string take() { return std::move(out_); }

 private:
  enum class Break { None, Line, Blank };

  void walk(Node n) {
    if (n.kind() == NodeKind::Error) ok_ = false;
    // An unclosed list or seen takes no Error node, but its layout is no fixed point
    // ("goto(10, ; goto(5, 5)"): refused.
    if (unclosed(n)) ok_ = false;
    bool item_level = n.kind() == NodeKind::Body || n.kind() == NodeKind::File;
    for (Element e : n.children()) {
      if (e.is_node()) {
        Node c(&t_, e.index());
        if (item_level) before_item(n, c);
        walk(c);
        if (c.kind() == NodeKind::Task) after_task_ = true;
      } else {
        on_token(n, e.index());
      }
    }
  }

  static bool unclosed(Node n) {
    switch (n.kind()) {
      case NodeKind::Seen: return n.child_token(K::RBrace) == UINT32_MAX;
      case NodeKind::ValueList: case NodeKind::ArgList: case NodeKind::ParamList: case NodeKind::ParenGuard:
        return n.child_token(K::RParen) == UINT32_MAX;
      default: return false;
    }
  }

  // Each item (task, step, break, branch) starts a line; a blank line the user left
  // before it is kept, except right after a '{'.
  void before_item(Node parent, Node item) {
    if (parent.kind() == NodeKind::File && item.kind() == NodeKind::Task) {
      request(out_.empty() ? Break::None : (after_task_ || newlines_ >= 2) ? Break::Blank : Break::Line);
    } else {
      request(newlines_ >= 2 && !just_opened_ ? Break::Blank : Break::Line);
    }
    line_indent_ = indent_;
    after_task_ = false;
  }

  void on_token(Node parent, uint32_t tok) {
    K k = t_.token_kind(tok);
    switch (k) {
      case K::Whitespace: return;
      case K::Newline: ++newlines_; return;
      case K::Comment: return comment(parent, tok);
      case K::Eof: return;
      case K::Error: ok_ = false; return;
      case K::String: ok_ = ok_ && is_closed_string(t_.token_text(tok)); break;
      default: break;
    }
    if (dropped(parent, k)) return;
    if (parent.kind() == NodeKind::Body && k == K::RBrace) return close_body(parent, tok);
    emit_word(tok);
    if (parent.kind() == NodeKind::Body && k == K::LBrace) open_body();
  }

  // ';' between steps becomes a line break; '()' after a task call says nothing.
  bool dropped(Node parent, K k) const {
    if (k == K::Semicolon) return true;
    if (parent.kind() == NodeKind::ArgList && (k == K::LParen || k == K::RParen))
      return !parent.child(NodeKind::Arg);
    return false;
  }

  void open_body() {
    ++indent_;
    just_opened_ = true;
  }

  void close_body(Node body, uint32_t tok) {
    --indent_;
    if (BodyView(body).items().empty() && !has_comment(body)) {
      out_ += '}';  // an empty body is written "{}"
    } else {
      request(Break::Line);
      line_indent_ = indent_;
      emit_text(t_.token_text(tok), K::RBrace);
    }
    just_opened_ = false;
  }

  bool has_comment(Node n) const {
    for (Element e : n.children())
      if (!e.is_node() && t_.token_kind(e.index()) == K::Comment) return true;
    return false;
  }

  void comment(Node parent, uint32_t tok) {
    bool own_line = newlines_ > 0 || out_.empty() || out_.back() == '\n';
    if (own_line) {
      bool item_level = parent.kind() == NodeKind::Body || parent.kind() == NodeKind::File;
      bool blank = (newlines_ >= 2 && !just_opened_) || (after_task_ && parent.kind() == NodeKind::File);
      request(blank ? Break::Blank : Break::Line);
      line_indent_ = item_level ? indent_ : indent_ + 2;  // a comment inside a step: continuation
      flush_break();
    } else {
      out_ += ' ';
    }
    std::string_view text = t_.token_text(tok);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.remove_suffix(1);
    out_ += text;
    newlines_ = 0;
    after_task_ = false;
    just_opened_ = just_opened_ && !own_line;  // "{ # why" still counts as just opened
    // What follows a comment must start a new line; inside a step, as a continuation.
    request(Break::Line);
    line_indent_ = indent_ + 2;
  }

  void emit_word(uint32_t tok) {
    emit_text(t_.token_text(tok), t_.token_kind(tok));
  }

  void emit_text(std::string_view text, K k) {
    if (pending_ != Break::None) flush_break();
    else if (!out_.empty() && space_before(k)) out_ += ' ';
    out_ += text;
    prev_ = k;
    newlines_ = 0;
    just_opened_ = false;
  }

  bool space_before(K k) const {
    if (k == K::RParen || k == K::Comma) return false;
    if (prev_ == K::LParen || prev_ == K::At) return false;
    if (k == K::LParen) return prev_ != K::Ident;
    return true;
  }

  void request(Break b) {
    if (out_.empty()) return;
    if (b > pending_) pending_ = b;
  }

  void flush_break() {
    if (pending_ == Break::None) return;
    out_ += '\n';
    if (pending_ == Break::Blank) out_ += '\n';
    out_.append(static_cast<size_t>(line_indent_) * 2, ' ');
    pending_ = Break::None;
  }

  const SyntaxTree& t_;
  std::string out_;
  Break pending_ = Break::None;
  int indent_ = 0;
  int line_indent_ = 0;
  int newlines_ = 0;        // line ends in the source since the last token written
  bool just_opened_ = false;  // nothing written since a body's '{'
  bool after_task_ = false;   // the last thing written closed a task
  K prev_ = K::Eof;
  bool ok_ = true;
};

}  // namespace

std::optional<std::string> format(const SyntaxTree& tree) {
  Formatter f(tree);
  if (!f.run()) return std::nullopt;
  return f.take();
}

}  // namespace spbd::syntax
