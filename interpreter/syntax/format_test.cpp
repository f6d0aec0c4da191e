// Unit tests of the formatter: the canonical layout, comments and blank lines kept,
// idempotence, and no significant token gained or lost.
#include "spbd/syntax/format.h"

#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "spbd/syntax/parser.h"

namespace spbd::syntax {
namespace {

struct SignificantToken {
  TokenKind kind;
  std::string text;
  bool operator==(const SignificantToken&) const = default;
};

void PrintTo(const SignificantToken& t, std::ostream* os) { *os << t.text; }

// The tokens formatting must keep, in order: all but trivia, ';' and the empty '()' of a call.
void collect_significant(Node n, std::vector<SignificantToken>& out) {
  const SyntaxTree& t = n.tree();
  bool empty_call_parens = n.kind() == NodeKind::ArgList && !n.child(NodeKind::Arg);
  for (Element e : n.children()) {
    if (e.is_node()) {
      collect_significant(Node(&t, e.index()), out);
      continue;
    }
    TokenKind k = t.token_kind(e.index());
    if (is_trivia(k) || k == TokenKind::Eof || k == TokenKind::Semicolon) continue;
    if (empty_call_parens && (k == TokenKind::LParen || k == TokenKind::RParen)) continue;
    out.push_back({k, std::string(t.token_text(e.index()))});
  }
}

std::vector<SignificantToken> significant(const SyntaxTree& tree) {
  std::vector<SignificantToken> out;
  collect_significant(tree.root(), out);
  return out;
}

// Formats `text`, which must parse clean, and checks what holds for every formatting:
// the result parses clean, formats to itself, and keeps the significant tokens.
std::string formatted(std::string_view text) {
  ParseResult in = parse(std::string(text));
  EXPECT_TRUE(in.ok()) << render_all(in.diagnostics, SourceText("input.task", text));
  std::optional<std::string> once = format(*in.tree);
  if (!once) {
    ADD_FAILURE() << "format refused a clean file";
    return {};
  }
  ParseResult again = parse(*once);
  EXPECT_TRUE(again.diagnostics.empty()) << "formatted text does not parse clean:\n" << *once;
  EXPECT_EQ(format(*again.tree), *once) << "formatting is not idempotent";
  EXPECT_EQ(significant(*in.tree), significant(*again.tree));
  return *once;
}

TEST(Format, CanonicalSpacingAndIndentation) {
  EXPECT_EQ(formatted("task   t{forward until  movedBy( 1 ,2 )\nloop 3{and{a}}}"),
            "task t {\n"
            "  forward until movedBy(1, 2)\n"
            "  loop 3 {\n"
            "    and {\n"
            "      a\n"
            "    }\n"
            "  }\n"
            "}\n");
}

TEST(Format, TaskHeaders) {
  EXPECT_EQ(formatted("task u(a=1,b = _)from \"x\"{}"), "task u(a = 1, b = _) from \"x\" {}\n");
}

TEST(Format, SemicolonsBecomeLineBreaks) {
  EXPECT_EQ(formatted("task t { forward; backward ;; turn_left; }"),
            "task t {\n  forward\n  backward\n  turn_left\n}\n");
}

TEST(Format, EmptyCallParensAreDropped) {
  EXPECT_EQ(formatted("task t { patrol(); square( side=2 ) ; at_goal() }"),
            "task t {\n  patrol\n  square(side = 2)\n  at_goal\n}\n");
}

TEST(Format, EmptyAtomParensStay) {
  EXPECT_EQ(formatted("task t { forward until bumped() }"), "task t {\n  forward until bumped()\n}\n");
}

TEST(Format, TrailingAndOwnLineCommentsStayWhereTheyWere) {
  EXPECT_EQ(formatted("# head\ntask t { # open\n  forward   # why   \n    # own line\n  backward\n}  # after\n"),
            "# head\n"
            "task t { # open\n"
            "  forward # why\n"
            "  # own line\n"
            "  backward\n"
            "} # after\n");
}

TEST(Format, CommentsInsideAStepAreContinuations) {
  EXPECT_EQ(formatted("task t {\n  goto(1, # one\n  2)\n  forward until (a # x\n or b)\n}"),
            "task t {\n"
            "  goto(1, # one\n"
            "      2)\n"
            "  forward until (a # x\n"
            "      or b)\n"
            "}\n");
}

TEST(Format, BlankLinesAreKeptAtMostOne) {
  EXPECT_EQ(formatted("task t {\n\n\n  forward\n\n\n\n  backward\n\n\n}\n\n\n\ntask u {}\n\n\n"),
            "task t {\n  forward\n\n  backward\n}\n\ntask u {}\n");
}

TEST(Format, OneBlankLineBetweenTasks) {
  EXPECT_EQ(formatted("task a {} task b {}\ntask c {}"), "task a {}\n\ntask b {}\n\ntask c {}\n");
}

TEST(Format, CommentsBetweenTasks) {
  EXPECT_EQ(formatted("# head\ntask a {}\n\n\n# between\n\ntask b {}\n# tail"),
            "# head\ntask a {}\n\n# between\n\ntask b {}\n\n# tail\n");
}

TEST(Format, CrLfBecomesLf) {
  EXPECT_EQ(formatted("task t {\r\n  forward # c\r\n\r\n\r\n  backward\r\n}\r\n"),
            "task t {\n  forward # c\n\n  backward\n}\n");
}

TEST(Format, ProvenanceStaysOnItsStep) {
  EXPECT_EQ(formatted("task t {\n  forward until movedBy(1.02)@( 1.02,0.00 , 0 )seen{at(1.02, 0.00)  clear(front)}\n}"),
            "task t {\n  forward until movedBy(1.02) @(1.02, 0.00, 0) seen { at(1.02, 0.00) clear(front) }\n}\n");
}

TEST(Format, BreaksAndBranches) {
  EXPECT_EQ(formatted("task t { on adjacent(front)->back_off; break when not (a or b) }"),
            "task t {\n  on adjacent(front) -> back_off\n  break when not (a or b)\n}\n");
}

TEST(Format, NumbersAndNamesStayAsWritten) {
  EXPECT_EQ(formatted("task t { goto(+1.50, -0.0) ; turn_by(1e3) ; move_by(.5) }"),
            "task t {\n  goto(+1.50, -0.0)\n  turn_by(1e3)\n  move_by(.5)\n}\n");
}

TEST(Format, EmptyAndCommentOnlyFiles) {
  EXPECT_EQ(formatted(""), "");
  EXPECT_EQ(formatted("\n\n\n"), "");
  EXPECT_EQ(formatted("# a\n\n\n# b\n"), "# a\n\n# b\n");
}

TEST(Format, RefusesTextWithErrorNodes) {
  EXPECT_EQ(format(*parse("task t { forward until a b }").tree), std::nullopt);
  EXPECT_EQ(format(*parse("task t { $ }").tree), std::nullopt);
  EXPECT_EQ(format(*parse("}").tree), std::nullopt);
}

TEST(Format, RefusesTextWithAnUnclosedString) {
  // An unclosed string ends at its line's end; joined to the next line it would take in
  // the tokens there (found by fuzzing: f(" and "( on two lines became f(" "(, a closed string).
  EXPECT_EQ(format(*parse("task{f(\"\n\"(").tree), std::nullopt);
  EXPECT_EQ(format(*parse("task t from \"demo.json\n{}").tree), std::nullopt);
  EXPECT_EQ(format(*parse("task t from \"a\\\"\n{}").tree), std::nullopt);  // "a\" escapes its quote
  EXPECT_EQ(format(*parse("task t from \"a\\\\\" {}").tree), "task t from \"a\\\\\" {}\n");
}

// Found by the fuzz target: the '}' of "seen { a ; b" (or the ')' of "goto(10, ;") is
// missing, and the text formatted to something that formatted again to something else.
TEST(Format, RefusesAnUnclosedSeenOrList) {
  EXPECT_EQ(format(*parse("task t {\n  goto(10, ;  goto(5, 5)\n}\n").tree), std::nullopt);
  EXPECT_EQ(format(*parse("task t {\n  neutral @(1, 0, ;  neutral\n}\n").tree), std::nullopt);
  EXPECT_EQ(format(*parse("task t {\n  neutral seen { a ; b\n}\n").tree), std::nullopt);
  EXPECT_TRUE(format(*parse("task t {\n  neutral seen { a }\n}\n").tree));
}

TEST(Format, IdempotentOnThePapersTasks) {
  std::string text = formatted(R"(# Trajectory following.
task four_then_home {
  forward    until movedBy(2.0)
  turn_right until turnedBy(150)
  achieve at(0, 0)
}
task naive_tracking {
  loop { tracking_step }
  break when adjacent(front)
}
task patrol { loop { patrol_step } }
task brave_patrolling { patrol; naive_tracking }
)");
  EXPECT_EQ(formatted(text), text);
}

TEST(Format, SignificantTokensAreKeptInEveryLayout) {
  // formatted() checks the tokens; these inputs put line breaks wherever the grammar allows.
  for (const char* text : {"task\nt\n(\na\n=\n1\n)\nfrom\n\"r\"\n{\n}\n",
                           "task t {\n  forward\n  until a\n  @(1, 2, 3)\n  seen {\n  b\n  }\n}\n",
                           "task t {\n  on a\n  -> b\n  loop\n  3\n  {}\n  achieve\n  at(0, 0)\n}\n",
                           "task t { forward until (\n a\n and\n not\n b\n) }"})
    formatted(text);
}

}  // namespace
}  // namespace spbd::syntax
