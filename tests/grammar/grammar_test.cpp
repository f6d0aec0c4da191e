// Checks that grammar/spbd.ebnf and the parser agree: terminals, rules, generated sentences, layout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "spbd/syntax/format.h"
#include "spbd/syntax/lexer.h"
#include "spbd/syntax/parser.h"
#include "spbd/syntax/views.h"

namespace {

using namespace spbd::syntax;

// ---- A reader for the EBNF the grammar file is written in ----

struct Expr {
  enum Kind { Terminal, Ref, Special, Seq, Alt, Opt, Rep } kind;
  std::string text;          // Terminal: its spelling; Ref: the rule named; Special: the words
  std::vector<Expr> parts;   // Seq, Alt: the parts; Opt, Rep: the one part
};
using Grammar = std::map<std::string, Expr>;

// rule = NAME "=" alt ";" ; alt = seq { "|" seq } ; seq = factor { factor } ;
// factor = TERMINAL | NAME | SPECIAL | "[" alt "]" | "{" alt "}" | "(" alt ")" .
// Comments do not nest. Throws std::runtime_error naming the line of a mistake.
class EbnfReader {
 public:
  explicit EbnfReader(std::string text) : s_(std::move(text)) {}

  Grammar read() {
    Grammar g;
    for (skip(); i_ < s_.size(); skip()) {
      std::string name = name_token();
      expect('=');
      Expr e = alt();
      expect(';');
      if (!g.emplace(name, std::move(e)).second) fail("rule '" + name + "' is defined twice");
    }
    return g;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    auto line = std::count(s_.begin(), s_.begin() + static_cast<long>(std::min(i_, s_.size())), '\n') + 1;
    throw std::runtime_error("spbd.ebnf:" + std::to_string(line) + ": " + what);
  }
  void skip() {
    while (i_ < s_.size()) {
      if (std::isspace(static_cast<unsigned char>(s_[i_]))) {
        ++i_;
      } else if (s_.compare(i_, 2, "(*") == 0) {
        size_t end = s_.find("*)", i_ + 2);
        if (end == std::string::npos) fail("a comment is not closed");
        i_ = end + 2;
      } else {
        break;
      }
    }
  }
  char peek() {
    skip();
    return i_ < s_.size() ? s_[i_] : '\0';
  }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++i_;
  }
  static bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
  std::string name_token() {
    skip();
    size_t start = i_;
    while (i_ < s_.size() && is_name_char(s_[i_])) ++i_;
    if (i_ == start) fail("expected a rule name");
    return s_.substr(start, i_ - start);
  }
  std::string quoted(char close) {
    size_t end = s_.find(close, ++i_);
    if (end == std::string::npos) fail("a terminal or special sequence is not closed");
    std::string t = s_.substr(i_, end - i_);
    i_ = end + 1;
    return t;
  }

  Expr alt() {
    Expr e{Expr::Alt, {}, {seq()}};
    while (peek() == '|') {
      ++i_;
      e.parts.push_back(seq());
    }
    return e.parts.size() == 1 ? std::move(e.parts[0]) : e;
  }
  Expr seq() {
    Expr e{Expr::Seq, {}, {}};
    for (char c = peek(); c != '|' && c != ';' && c != ']' && c != '}' && c != ')'; c = peek())
      e.parts.push_back(factor());
    if (e.parts.empty()) fail("expected a terminal, a rule name or a bracket");
    return e.parts.size() == 1 ? std::move(e.parts[0]) : e;
  }
  Expr factor() {
    char c = peek();
    if (c == '"') return {Expr::Terminal, quoted('"'), {}};
    if (c == '?') return {Expr::Special, quoted('?'), {}};
    if (is_name_char(c)) return {Expr::Ref, name_token(), {}};
    const char* close = c == '[' ? "]" : c == '{' ? "}" : c == '(' ? ")" : nullptr;
    if (!close) fail(std::string("unexpected '") + c + "'");
    ++i_;
    Expr inner = alt();
    expect(*close);
    if (c == '(') return inner;
    return {c == '[' ? Expr::Opt : Expr::Rep, {}, {std::move(inner)}};
  }

  std::string s_;
  size_t i_ = 0;
};

const Grammar& grammar() {
  static const Grammar g = [] {
    std::ifstream in(SPBD_GRAMMAR_FILE);
    if (!in) throw std::runtime_error("cannot open " SPBD_GRAMMAR_FILE);
    std::stringstream text;
    text << in.rdbuf();
    return EbnfReader(text.str()).read();
  }();
  return g;
}

void visit(const Expr& e, Expr::Kind kind, std::set<std::string>& out) {
  if (e.kind == kind) out.insert(e.text);
  for (const Expr& p : e.parts) visit(p, kind, out);
}
std::set<std::string> terminals(const Expr& e) {
  std::set<std::string> out;
  visit(e, Expr::Terminal, out);
  return out;
}

// ---- The lexer's words ----

std::set<std::string> lexer_spellings() {  // keywords and punctuation
  std::set<std::string> out;
  for (int k = 0; k <= static_cast<int>(TokenKind::Eof); ++k)  // Eof is the enum's last
    if (auto s = spelling(static_cast<TokenKind>(k)); !s.empty()) out.emplace(s);
  return out;
}
std::set<std::string> motor_states() { return {std::begin(kMotorStates), std::end(kMotorStates)}; }
std::set<std::string> commands() {
  std::set<std::string> out;
  for (const auto& c : kCommands) out.emplace(c.name);
  return out;
}

TEST(Grammar, TerminalsAreExactlyTheLexersWords) {
  std::set<std::string> used;
  for (const auto& [name, e] : grammar()) used.merge(terminals(e));
  std::set<std::string> known = lexer_spellings();
  known.merge(motor_states());
  known.merge(commands());
  for (const auto& t : used) EXPECT_TRUE(known.count(t)) << "\"" << t << "\" is not a word of the lexer";
  for (const auto& w : known) EXPECT_TRUE(used.count(w)) << "\"" << w << "\" is missing from the grammar";
  // The contextual words sit in their own rules.
  ASSERT_TRUE(grammar().count("motor_state") && grammar().count("command"));
  EXPECT_EQ(terminals(grammar().at("motor_state")), motor_states());
  EXPECT_EQ(terminals(grammar().at("command")), commands());
}

TEST(Grammar, RulesAreDefinedAndReachableFromFile) {
  const Grammar& g = grammar();
  for (const auto& [name, e] : g) {
    std::set<std::string> refs;
    visit(e, Expr::Ref, refs);
    for (const auto& r : refs) EXPECT_TRUE(g.count(r)) << "rule '" << name << "' uses undefined '" << r << "'";
  }
  std::set<std::string> reached{"file"};
  std::vector<std::string> pending{"file"};
  while (!pending.empty()) {
    std::string name = pending.back();
    pending.pop_back();
    if (!g.count(name)) continue;
    std::set<std::string> refs;
    visit(g.at(name), Expr::Ref, refs);
    for (const auto& r : refs)
      if (reached.insert(r).second) pending.push_back(r);
  }
  for (const auto& [name, e] : g) EXPECT_TRUE(reached.count(name)) << "rule '" << name << "' is unreachable";
}

// ---- Sentences generated from the grammar ----

// The IDENTs of generated sentences: none is a keyword, motor state or command.
const std::vector<std::string> kNames = {"patrol", "side", "target", "front", "center", "x1", "Obj_2", "_any"};

// Random sentences from `file`. Past kDeep rule expansions it takes the alternative of
// least derivation height and no optional parts, so every sentence is finite. The grammar
// has NEWLINE only in `sep`, so the sentences keep the layout rules.
class Generator {
 public:
  static constexpr int kDeep = 14;

  explicit Generator(const Grammar& g) : g_(g) {
    for (const auto& [name, e] : g) height_[name] = kInfinite;
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto& [name, e] : g) {
        int h = height(e);
        if (h < height_[name]) height_[name] = h, changed = true;
      }
    }
  }

  std::string sentence() {
    out_.clear();
    rule("file", 0);
    return out_;
  }
  std::set<std::string> rules_used, terminals_used;

 private:
  static constexpr int kInfinite = 1 << 20;

  int height(const Expr& e) const {
    int h = 0;
    switch (e.kind) {
      case Expr::Terminal: case Expr::Special: case Expr::Opt: case Expr::Rep: return 0;
      case Expr::Ref: return g_.count(e.text) ? std::min(kInfinite, 1 + height_.at(e.text)) : kInfinite;
      case Expr::Seq: for (const Expr& p : e.parts) h = std::max(h, height(p)); return h;
      case Expr::Alt: h = kInfinite; for (const Expr& p : e.parts) h = std::min(h, height(p)); return h;
    }
    return kInfinite;
  }
  const Expr& lowest(const Expr& alt) const {
    return *std::min_element(alt.parts.begin(), alt.parts.end(),
                             [&](const Expr& a, const Expr& b) { return height(a) < height(b); });
  }
  size_t pick(size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }

  void word(std::string_view w) {
    if (!out_.empty()) out_ += ' ';
    out_ += w;
  }
  void sample(const std::string& rule_name) {
    static const std::map<std::string, std::vector<std::string>> samples{
        {"IDENT", kNames},
        {"NUMBER", {"1", "-0.5", "2.25", ".5", "1e3"}},
        {"STRING", {"\"demos/d1.json\"", "\"demos/a \\\" b.json\""}},
        // Trivia the grammar allows at a line end, too: CR LF, a comment, a blank line.
        {"NEWLINE", {"\n", "\r\n", "# note\n", "\n\n"}},
    };
    auto it = samples.find(rule_name);
    ASSERT_NE(it, samples.end()) << "no samples for lexical rule " << rule_name;
    word(it->second[pick(it->second.size())]);
  }

  void rule(const std::string& name, int depth) {
    rules_used.insert(name);
    const Expr& e = g_.at(name);
    if (e.kind == Expr::Special) return sample(name);
    gen(e, depth + 1);
  }
  void gen(const Expr& e, int depth) {
    bool deep = depth > kDeep;
    switch (e.kind) {
      case Expr::Terminal: terminals_used.insert(e.text); return word(e.text);
      case Expr::Ref: return rule(e.text, depth);
      case Expr::Special: return;  // only a whole lexical rule is special: see rule()
      case Expr::Seq: for (const Expr& p : e.parts) gen(p, depth); return;
      case Expr::Alt: return gen(deep ? lowest(e) : e.parts[pick(e.parts.size())], depth);
      case Expr::Opt: if (!deep && pick(2)) gen(e.parts[0], depth); return;
      case Expr::Rep: for (size_t n = deep ? 0 : pick(3); n > 0; --n) gen(e.parts[0], depth); return;
    }
  }

  const Grammar& g_;
  std::map<std::string, int> height_;
  std::mt19937 rng_{20240611};
  std::string out_;
};

std::string diagnostics_of(const std::string& text, const ParseResult& r) {
  return render_all(r.diagnostics, SourceText("generated.task", text));
}

// The sentence parses cleanly, prints back byte for byte, and formats idempotently.
testing::AssertionResult agrees_with_parser(const std::string& text) {
  ParseResult r = parse(text);
  if (!r.ok())
    return testing::AssertionFailure() << "grammar sentence does not parse:\n" << text << "\n" << diagnostics_of(text, r);
  if (print(*r.tree) != text) return testing::AssertionFailure() << "does not print back:\n" << text;
  std::optional<std::string> f = format(*r.tree);
  if (!f) return testing::AssertionFailure() << "format() failed on:\n" << text;
  ParseResult again = parse(*f);
  if (!again.ok())
    return testing::AssertionFailure() << "formatted text does not parse:\n" << *f << "\n" << diagnostics_of(*f, again);
  std::optional<std::string> f2 = format(*again.tree);
  if (f2 != f)
    return testing::AssertionFailure() << "format is not idempotent on:\n" << text << "\nonce:\n" << *f
                                       << "\ntwice:\n" << f2.value_or("(failed)");
  return testing::AssertionSuccess();
}

TEST(Grammar, SampleNamesAreIdents) {
  for (const std::string& name : kNames) {
    std::vector<Token> toks = lex(name);
    ASSERT_EQ(toks.size(), 2u) << name;
    EXPECT_EQ(toks[0].kind, TokenKind::Ident) << name;
    EXPECT_FALSE(is_motor_state(name) || find_command(name)) << name;
  }
}

TEST(Grammar, GeneratedSentencesParseRoundTripAndFormat) {
  Generator gen(grammar());
  for (int i = 0; i < 5000; ++i) {
    std::string s = gen.sentence();
    ASSERT_TRUE(agrees_with_parser(s)) << "sentence #" << i;
  }
  // The sentences used the whole grammar.
  for (const auto& [name, e] : grammar()) EXPECT_TRUE(gen.rules_used.count(name)) << "never generated: " << name;
  std::set<std::string> all;
  for (const auto& [name, e] : grammar()) all.merge(terminals(e));
  for (const auto& t : all) EXPECT_TRUE(gen.terminals_used.count(t)) << "never generated: \"" << t << "\"";
}

// Text the grammar does not derive, which the parser must reject too.
TEST(Grammar, ParserRejectsTextOutsideTheGrammar) {
  const char* tasks[] = {"task {}",      "task _ {}",       "task loop {}",  "task t from demo {}",
                         "task t(1) {}", "task t(x = ) {}", "task t(x,) {}", "task t",
                         "forward"};
  for (const char* text : tasks) EXPECT_FALSE(parse(text).ok()) << text;
  const char* bodies[] = {
      "on a -> on b -> c",   "on a -> break when b", "forward(1)",          "patrol(1)",
      "goto(x = 1)",         "achieve",              "achieve 1",           "forward until 1",
      "forward until a b",   "forward seen { 1 }",   "loop 1 2 { }",        "and 3 { }",
      "break a",             "break when",           "on a",                "on a ->",
      "forward until a seen { b } @(1, 2, 3)",       "forward @(1, 2, 3) @(1, 2, 3)",
      "forward until a guessed @(1, 2, 3)",          "forward until a seen { b } guessed",
      "forward until a guessed guessed",             "patrol guessed",
      "until a",             "{ forward }",          "forward until (a",    "forward until a)",
      "loop _ { }",          "patrol(side = 1,)",    "goto(1,)",            "forward until at(0,)",
  };
  for (const char* body : bodies) {
    std::string text = std::string("task t {\n") + body + "\n}\n";
    EXPECT_FALSE(parse(text).ok()) << text;
  }
}

// ---- The layout rules stated in the grammar's comments ----

size_t items_in_first_task(const ParseResult& r) {
  auto tasks = FileView(*r.tree).tasks();
  return tasks.empty() ? 0 : tasks[0].body().items().size();
}

TEST(Grammar, LayoutRules) {
  struct Case {
    const char* body;  // inside "task t { ... }"
    bool ok;
  };
  const Case cases[] = {
      // 1. Items end at a line end, ';' or '}'; a step goes on with a token no item begins.
      {"forward forward", false}, {"forward; forward", true}, {"forward\nforward", true},
      {"forward\nuntil clear(front)", true}, {"forward until a\n@(1, 2, 3)\nseen { b }", true},
      {"break\nwhen a", true}, {"on a\n->\nback_off", true}, {"loop\n3\n{ forward }", true},
      {"achieve\nat(0, 0)", true}, {"patrol @(1, 2, 3)", false},
      {"forward until a @(1, 2, 3)\nguessed\nseen { b }", true}, {"forward until a\nguessed", true},
      // 2. A guard is on one line, but inside parentheses.
      {"forward until a and\nb", false}, {"forward until not\na", false},
      {"forward until (a\nor b)", true}, {"forward until (not\na and\nb)", true},
      {"forward until a\nand b", false}, {"forward until a\nor { b }", true},
      // 3. The guard after 'until', 'when', 'on' starts on the keyword's line.
      {"forward until\na", false}, {"break when\na", false}, {"on\na -> b", false},
      // 4. '(' on the name's line.
      {"goto\n(1, 2)", false}, {"patrol\n(side = 1)", false}, {"forward until a\n(1)", false},
      {"goto(1, 2)", true}, {"patrol(side = 1)", true},
      // 5. A name before 'until' that is not a motor state.
      {"forwad until a", false}, {"patrol\nuntil a", false},
  };
  for (const Case& c : cases) {
    std::string text = std::string("task t {\n") + c.body + "\n}\n";
    ParseResult r = parse(text);
    EXPECT_EQ(r.ok(), c.ok) << text << diagnostics_of(text, r);
  }
  // 2: at the start of a line 'and' begins a block; in parentheses it continues the guard.
  EXPECT_EQ(items_in_first_task(parse("task t {\nforward until a\nand { b }\n}")), 2u);
  EXPECT_EQ(items_in_first_task(parse("task t {\nforward until (a\nand b)\n}")), 1u);
  // 5: the message names the mistake.
  ParseResult typo = parse("task t { forwad until a }");
  ASSERT_FALSE(typo.diagnostics.empty());
  EXPECT_NE(typo.diagnostics[0].message.find("unknown motor state 'forwad'"), std::string::npos);
}

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

TEST(Grammar, NestingIsLimitedToMaxNesting) {
  auto loops = [](int n) { return "task t { " + repeat("loop { ", n) + repeat("} ", n) + "}"; };
  auto nots = [](int n) { return "task t { forward until " + repeat("not ", n) + "a }"; };
  auto parens = [](int n) { return "task t { forward until " + repeat("(", n) + "a" + repeat(")", n) + " }"; };
  auto mixed = [](int n) {  // blocks, branch steps and parentheses count together
    return "task t { " + repeat("on a -> loop { ", n / 2) + "forward until " + repeat("(", n % 2) + "a" +
           repeat(")", n % 2) + repeat(" }", n / 2) + " }";
  };
  for (auto make : {+loops, +nots, +parens, +mixed}) {
    EXPECT_TRUE(parse(make(kMaxNesting)).ok()) << make(kMaxNesting).substr(0, 60);
    EXPECT_FALSE(parse(make(kMaxNesting + 1)).ok()) << make(kMaxNesting + 1).substr(0, 60);
  }
}

}  // namespace
