// The worldfile parser: Stage's grammar (worldfile.cc's ParseTokens), with error recovery.
#include "world/worldfile_parser.h"

#include <algorithm>
#include <charconv>

#include "world/worldfile_lexer.h"

namespace spbd::world {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

bool has_brackets(std::string_view w) { return w.find_first_of("[]") != std::string_view::npos; }

// A Stage number: [+-] digits [. digits] | [+-] . digits  (worldfile.cc takes + - . and
// digits; atof reads no more than this, and Stage then reads no exponent).
bool is_stage_number(std::string_view s) {
  size_t i = !s.empty() && (s[0] == '+' || s[0] == '-') ? 1 : 0;
  size_t digits = 0;
  while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  }
  return digits > 0 && i == s.size();
}

bool looks_like_exponent(std::string_view s) {
  size_t e = s.find_first_of("eE");
  return e != std::string_view::npos && e > 0 && is_stage_number(s.substr(0, e));
}

std::string number_problem(std::string_view s) {
  if (looks_like_exponent(s))
    return "Stage cannot read the exponent in '" + std::string(s) + "': write the number out in full";
  return "malformed number '" + std::string(s) + "'";
}

std::string describe(std::string_view text, const WfToken& t) {
  switch (t.kind) {
    case WfTokenKind::Word: return "'" + std::string(token_text(text, t)) + "'";
    case WfTokenKind::Number: return "number '" + std::string(token_text(text, t)) + "'";
    case WfTokenKind::String: return "string \"" + std::string(token_text(text, t)) + "\"";
    case WfTokenKind::Open: return "'('";
    case WfTokenKind::Close: return "')'";
    case WfTokenKind::OpenTuple: return "'['";
    case WfTokenKind::CloseTuple: return "']'";
    case WfTokenKind::Newline: return "end of line";
    case WfTokenKind::End: return "end of file";
  }
  return "token";
}

bool starts_value(WfTokenKind k) {
  return k == WfTokenKind::Number || k == WfTokenKind::String || k == WfTokenKind::OpenTuple;
}

// A model or a property, as item() reads it.
using Item = std::variant<std::monostate, WfWrittenEntity, WfProperty>;

// One mistake gives one message, and the rest of the file is still read.
class Parser {
 public:
  Parser(std::string_view text, WfFileReport& report)
      : text_(text), report_(report), toks_(lex_worldfile(text, report)) {}

  // file := { statement }
  WfWrittenFile run() {
    WfWrittenFile out{report_.file(), {}};
    while (peek().kind != WfTokenKind::End && !report_.full()) statement(out);
    return out;
  }

 private:
  const WfToken& peek() const { return toks_[i_]; }
  WfToken take() { return i_ + 1 < toks_.size() ? toks_[i_++] : toks_[i_]; }
  std::string text_of(const WfToken& t) const { return std::string(token_text(text_, t)); }
  void skip_newlines() {
    while (peek().kind == WfTokenKind::Newline) take();
  }
  const WfToken& peek_past_newlines() const {
    size_t j = i_;
    while (toks_[j].kind == WfTokenKind::Newline) ++j;
    return toks_[j];
  }

  // statement := include | define | item      (a top-level item is a model or a global)
  void statement(WfWrittenFile& out) {
    unwinding_ = false;
    const WfToken& t = peek();
    if (t.kind == WfTokenKind::Newline)
      take();
    else if (t.kind == WfTokenKind::Word && text_of(t) == "include")
      include(out);
    else if (t.kind == WfTokenKind::Word && text_of(t) == "define")
      define(out);
    else if (t.kind == WfTokenKind::Word)
      keep(item(0), out);
    else if (t.kind == WfTokenKind::Close)
      report_.error(take().offset, "unmatched ')'");
    else
      report_.error(take().offset, "unexpected " + describe(text_, t) + " at the top level of the file");
  }

  static void keep(Item it, WfWrittenFile& out) {
    if (auto* e = std::get_if<WfWrittenEntity>(&it))
      out.statements.emplace_back(std::move(*e));
    else if (auto* p = std::get_if<WfProperty>(&it))
      out.statements.emplace_back(std::move(*p));
  }

  // include := "include" STRING        (on one line; Stage skips the rest of that line)
  void include(WfWrittenFile& out) {
    WfToken word = take();
    const WfToken& name = peek();
    if (name.kind != WfTokenKind::String) {
      report_.error(word.offset,
                    "include needs a file name in double quotes on its line: include \"pioneer.inc\"");
      return skip_statement();
    }
    if (name.offset == word.offset + word.length)
      report_.error(name.offset, "Stage needs a space between include and the file name");
    out.statements.emplace_back(WfInclude{text_of(take()), name.offset});
    if (peek().kind == WfTokenKind::Newline || peek().kind == WfTokenKind::End) return;
    report_.warning(peek().offset, "Stage ignores the rest of an include line");
    while (peek().kind != WfTokenKind::Newline && peek().kind != WfTokenKind::End) take();
  }

  // define := "define" NAME PARENT "(" body ")"
  void define(WfWrittenFile& out) {
    WfToken word = take();
    skip_newlines();
    if (peek().kind != WfTokenKind::Word) {
      report_.error(word.offset, "define needs a name and a parent type: define NAME PARENT ( ... )");
      return skip_statement();
    }
    WfToken name = take();
    if (has_brackets(text_of(name)))
      return bad_define(name, "a define's name cannot have [ ]: '" + text_of(name) + "'");
    skip_newlines();
    if (peek().kind != WfTokenKind::Word)
      return bad_define(name, "define '" + text_of(name) + "' needs a parent type: define " + text_of(name) +
                                  " model ( ... )");
    WfToken parent = take();
    skip_newlines();
    if (peek().kind != WfTokenKind::Open)
      return bad_define(peek(), "define '" + text_of(name) +
                                    "' takes one parent type, then ( ... ): define " + text_of(name) + " " +
                                    text_of(parent) + " ( ... )");
    WfDefine d{text_of(name), name.offset,
               WfWrittenEntity{text_of(parent), report_.file(), parent.offset, {}, {}}};
    if (has_brackets(d.body.type))
      report_.error(parent.offset, "a model type cannot have [ ]: '" + d.body.type + "'");
    take();
    body(d.body, 1, "define '" + d.name + "'");
    if (!has_brackets(d.body.type)) out.statements.emplace_back(std::move(d));
  }

  void bad_define(const WfToken& at, const std::string& message) {
    report_.error(at.offset, message);
    skip_statement();
  }

  // item := WORD "(" body ")" | WORD value      (a model or a property; the "(" may be on
  //                                              a later line, a value must be on the name's)
  Item item(int depth) {
    WfToken name = take();
    if (peek_past_newlines().kind == WfTokenKind::Open) return entity(name, depth);
    return property(name);
  }

  Item entity(const WfToken& name, int depth) {
    skip_newlines();
    WfToken open = take();
    if (depth >= kMaxWfNesting) {
      report_.error(open.offset, "models nested more than " + std::to_string(kMaxWfNesting) + " deep");
      skip_to_close();
      return {};
    }
    WfWrittenEntity e{text_of(name), report_.file(), name.offset, {}, {}};
    body(e, depth + 1, "'" + e.type + "'");
    if (!has_brackets(e.type)) return e;
    report_.error(name.offset, "a model type cannot have [ ]: '" + e.type + "'");
    return {};
  }

  // body := { item } ")"
  // An unclosed model is reported once, by the innermost; the models around it unwind.
  // (`what` names the model in messages: "'ranger'", or "define 'p2dx_sonar'".)
  void body(WfWrittenEntity& e, int depth, const std::string& what) {
    while (!report_.full() && !unwinding_) {
      const WfToken& t = peek();
      if (t.kind == WfTokenKind::Close) return void(take());
      if (t.kind == WfTokenKind::End) {
        report_.error(e.offset, what + " is not closed: ')' is missing");
        unwinding_ = true;
        return;
      }
      if (t.kind == WfTokenKind::Newline)
        take();
      else if (t.kind == WfTokenKind::Word)
        body_item(e, depth, what);
      else
        report_.error(take().offset, "unexpected " + describe(text_, t) + " inside " + what +
                                         ": it holds properties (name value) and models (type ( ... ))");
    }
  }

  void body_item(WfWrittenEntity& e, int depth, const std::string& what) {
    std::string word = text_of(peek());
    if (word == "define" || word == "include") {
      // Most often the ')' of a model above was forgotten: read on from the top level.
      report_.error(peek().offset, "'" + word + "' belongs at the top level of a file: is the ')' of " +
                                       what + " (line " + std::to_string(line_of(e.offset)) + ") missing?");
      unwinding_ = true;
      return;
    }
    Item it = item(depth);
    if (auto* child = std::get_if<WfWrittenEntity>(&it))
      e.children.push_back(std::move(*child));
    else if (auto* p = std::get_if<WfProperty>(&it))
      add_property(e.properties, std::move(*p));
  }

  // Stage keeps one value per name in a model: the last one written.
  void add_property(std::vector<WfProperty>& list, WfProperty p) {
    for (auto it = list.begin(); it != list.end(); ++it) {
      if (it->name != p.name || it->index != p.index) continue;
      report_.warning(p.offset,
                      "'" + text_of_name(p) + "' is set twice here; the last value counts, as in Stage");
      list.erase(it);
      break;
    }
    list.push_back(std::move(p));
  }

  static std::string text_of_name(const WfProperty& p) {
    return p.index < 0 ? p.name : p.name + "[" + std::to_string(p.index) + "]";
  }

  // property := NAME value        value := NUMBER | STRING | tuple
  Item property(const WfToken& name) {
    std::string word = text_of(name);
    auto split = split_property_name(word);
    if (!split) {
      report_.error(name.offset,
                    "malformed name '" + word +
                        "' (an index is written point[3]; a tuple needs a space before its '[')");
      skip_statement();
      return {};
    }
    WfProperty p{split->first, split->second, {}, false, report_.file(), name.offset};
    if (peek().kind == WfTokenKind::Newline && starts_value(peek_past_newlines().kind)) {
      report_.error(name.offset, "the value of '" + word + "' must be on the same line as its name");
      skip_newlines();
    }
    if (!value(p, word)) return {};
    return p;
  }

  bool value(WfProperty& p, const std::string& name) {
    const WfToken& t = peek();
    switch (t.kind) {
      case WfTokenKind::Number: return number(take(), p);
      case WfTokenKind::String: p.values.push_back(string_value(take())); return true;
      case WfTokenKind::OpenTuple: return tuple(p);
      case WfTokenKind::Word: {
        WfToken w = take();
        report_.error(w.offset,
                      "'" + text_of(w) +
                          "' is not a value: Stage reads numbers, \"strings\" and [ tuples ]; write \"" +
                          text_of(w) + "\"");
        p.values.push_back(WfValue{WfValue::Kind::Word, 0, text_of(w), report_.file(), w.offset});
        return true;
      }
      default: report_.error(p.offset, "'" + name + "' has no value (or, for a model, no '(')"); return false;
    }
  }

  bool number(const WfToken& t, WfProperty& p) {
    std::string s = text_of(t);
    std::optional<double> v = parse_wf_number(s);
    if (!v) {
      report_.error(t.offset, number_problem(s));
      return false;
    }
    p.values.push_back(WfValue{WfValue::Kind::Number, *v, s, report_.file(), t.offset});
    return true;
  }

  WfValue string_value(const WfToken& t) const {
    return WfValue{WfValue::Kind::String, 0, text_of(t), report_.file(), t.offset};
  }

  // tuple := "[" { NUMBER | STRING } "]"      (on one line, as Stage requires)
  bool tuple(WfProperty& p) {
    WfToken open = take();
    p.tuple = true;
    bool ok = true, broken = false;
    while (true) {
      const WfToken& t = peek();
      if (t.kind == WfTokenKind::Number)
        ok = number(take(), p) && ok;
      else if (t.kind == WfTokenKind::String)
        p.values.push_back(string_value(take()));
      else if (t.kind == WfTokenKind::CloseTuple)
        break;
      else if (t.kind == WfTokenKind::Newline)
        broken = true, take();
      else if (t.kind == WfTokenKind::Word && !broken)
        ok = false, report_.error(take().offset, "unexpected " + describe(text_, t) +
                                                     " in a tuple: it holds numbers and \"strings\"");
      else if (t.kind == WfTokenKind::OpenTuple)
        ok = false, report_.error(take().offset, "a tuple cannot hold a tuple");
      else {
        report_.error(open.offset, "']' is missing");
        return false;
      }
    }
    take();
    if (broken) report_.error(open.offset, "Stage needs a tuple on one line: no line breaks inside [ ]");
    return ok && !broken;
  }

  // Recovery: past the rest of the line, and any ( ... ) begun on it; stops before a ')'
  // that would close the model around.
  void skip_statement() {
    for (int depth = 0;;) {
      WfTokenKind k = peek().kind;
      if (k == WfTokenKind::End) return;
      if (k == WfTokenKind::Newline && depth == 0) return void(take());
      if (k == WfTokenKind::Close && depth-- == 0) return;
      if (k == WfTokenKind::Open) ++depth;
      take();
    }
  }

  // Past the ')' that matches a '(' just read, however deep (with no recursion).
  void skip_to_close() {
    for (int depth = 1; depth > 0 && peek().kind != WfTokenKind::End;) {
      WfTokenKind k = take().kind;
      if (k == WfTokenKind::Open) ++depth;
      if (k == WfTokenKind::Close) --depth;
    }
  }

  uint32_t line_of(uint32_t offset) const {
    return 1 + static_cast<uint32_t>(std::count(text_.begin(), text_.begin() + offset, '\n'));
  }

  std::string_view text_;
  WfFileReport& report_;
  std::vector<WfToken> toks_;
  size_t i_ = 0;
  bool unwinding_ = false;  // back to the top level, after a model found unclosed
};

// index := "[" digits "]"
bool read_index(std::string_view w, size_t& i, int& index) {
  size_t start = ++i;
  while (i < w.size() && is_digit(w[i])) ++i;
  if (i == start || i >= w.size() || w[i] != ']' || i - start > 9) return false;
  std::from_chars(w.data() + start, w.data() + i, index);
  ++i;
  return true;
}

}  // namespace

std::optional<std::pair<std::string, int>> split_property_name(std::string_view word) {
  if (!has_brackets(word)) return std::pair{std::string(word), -1};
  int index = -1;
  size_t last_open = std::string_view::npos;
  for (size_t i = 0; i < word.size();) {
    if (word[i] == ']') return std::nullopt;
    if (word[i] != '[') {
      ++i;
      continue;
    }
    last_open = i;
    if (!read_index(word, i, index)) return std::nullopt;
    if (i < word.size() && word[i] != '.' && word[i] != '[') return std::nullopt;
  }
  if (word.back() != ']') return std::pair{std::string(word), -1};
  return std::pair{std::string(word.substr(0, last_open)), index};
}

std::optional<double> parse_wf_number(std::string_view text) {
  if (!is_stage_number(text)) return std::nullopt;
  if (text[0] == '+') text.remove_prefix(1);
  double v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

WfWrittenFile parse_worldfile(std::string_view text, WfFileReport& report) {
  return Parser(text, report).run();
}

}  // namespace spbd::world
