// Unit tests of the parser: every construct parses clean and losslessly, tree shapes,
// recovery, and the exact messages (with line:col and caret) a user sees.
#include "spbd/syntax/parser.h"

#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "spbd/syntax/tree.h"

namespace spbd::syntax {
namespace {

// Parses `text` and asserts that the tree prints back to it byte for byte.
ParseResult parse_lossless(std::string_view text) {
  ParseResult r = parse(std::string(text));
  EXPECT_EQ(print(*r.tree), text) << "the tree lost or changed bytes";
  return r;
}

std::string rendered(const ParseResult& r, std::string_view text) {
  return render_all(r.diagnostics, SourceText("input.task", text));
}

// Parses `text` losslessly and asserts that it has no diagnostics at all.
ParseResult parse_clean(std::string_view text) {
  ParseResult r = parse_lossless(text);
  EXPECT_TRUE(r.diagnostics.empty()) << rendered(r, text);
  return r;
}

// What a user sees for `text`: every diagnostic rendered against "input.task".
std::string diagnostics_of(std::string_view text) { return rendered(parse_lossless(text), text); }

std::string repeat(std::string_view s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

// ---- every construct parses clean ----

TEST(Parser, EmptyTask) { parse_clean("task t {}\n"); }

TEST(Parser, SeveralTasksNeedNoSeparator) { parse_clean("task a {} task b {}\ntask c {\n}\n"); }

TEST(Parser, ParametersWithAndWithoutDefaults) {
  parse_clean("task square(side = 1.0, turns = 4, who, speed = -0.5, any = _) {}\n");
  parse_clean("task none() {}\n");
}

TEST(Parser, RecordingAfterFrom) {
  parse_clean("task demo_3 from \"demos/demo_3.json\" { forward }\n");
  parse_clean("task p(x = 1) from \"a \\\"quoted\\\" name\" {}\n");
}

TEST(Parser, TheFiveMotorStates) {
  parse_clean("task t {\n  neutral\n  forward\n  backward\n  turn_left\n  turn_right\n}\n");
}

TEST(Parser, MotorStepsUntilAGuard) {
  parse_clean("task t {\n  forward until movedBy(0.20)\n  turn_right until turnedBy(150)\n}\n");
}

TEST(Parser, UntilMayStartTheNextLine) { parse_clean("task t {\n  forward\n    until movedBy(1)\n}\n"); }

TEST(Parser, Achieve) { parse_clean("task t { achieve at(0, 0); achieve clear }\n"); }

TEST(Parser, TheFourCommands) {
  parse_clean("task t { goto(1.5, -2.0); turn_to(90); move_by(.5); turn_by(-45) }\n");
}

TEST(Parser, CommandValuesMaySpanLines) { parse_clean("task t {\n  goto(1,\n       2)\n}\n"); }

TEST(Parser, CallsWithAndWithoutArguments) {
  parse_clean("task t {\n  patrol\n  patrol()\n  square(side = 2.5, turns = n, who = _)\n}\n");
}

TEST(Parser, Blocks) {
  parse_clean(
      "task t {\n  and { forward; backward }\n  or {\n    goto(0, 0)\n    achieve at(1, 1)\n  }\n"
      "  loop { patrol }\n  loop 3 { patrol }\n  loop turns { patrol }\n  loop {}\n}\n");
}

TEST(Parser, BreakWhen) { parse_clean("task t {\n  loop { patrol }\n  break when adjacent(front)\n}\n"); }

TEST(Parser, BranchOnGuard) {
  parse_clean("task t {\n  on adjacent(front) -> back_off\n  on clear(_) -> loop { forward }\n}\n");
}

TEST(Parser, BreakAndBranchInsideABlock) {
  parse_clean("task t { loop { forward; break when timeout(3); on hit -> stop } }\n");
}

TEST(Parser, Guards) {
  parse_clean(
      "task t {\n"
      "  forward until a and b or c\n"
      "  forward until not not a\n"
      "  forward until (a or b) and not (c)\n"
      "  forward until objectSpotted(target, center) or at(-1, +2.5e3) or any(_)\n"
      "}\n");
}

TEST(Parser, GuardsInsideParenthesesMaySpanLines) {
  parse_clean("task t {\n  forward until (movedBy(1)\n    or clear(front)\n    and\n    not x)\n}\n");
}

TEST(Parser, Provenance) {
  parse_clean(
      "task t {\n"
      "  forward until movedBy(1.02) @(1.02, 0.00, 0) seen { at(1.02, 0.00) orientation(0) clear(front) }\n"
      "  turn_left @(1, 2, 90)\n"
      "  achieve at(0, 0) seen {}\n"
      "  goto(1, 1) @(1, 1, 45) seen {\n    clear(front)\n  }\n"
      "}\n");
}

TEST(Parser, CommentsBlankLinesAndSemicolons) {
  parse_clean("# file\n\ntask t { # open\n\n  forward # step\n  ;; backward ;\n  # last\n}\n# end");
}

TEST(Parser, CrLfLineEnds) { parse_clean("task t {\r\n  forward\r\n  backward\r\n}\r\n"); }

TEST(Parser, EmptyTextAndOnlyComments) {
  parse_clean("");
  parse_clean("# nothing\n\n# here\n");
}

TEST(Parser, ThePapersThreeExperiments) {
  parse_clean(R"(# Trajectory following: the digit "4" drawn relatively, then home absolutely.
task four_then_home {
  forward    until movedBy(2.0)
  turn_right until turnedBy(150)
  forward    until movedBy(1.6)
  turn_left  until turnedBy(150)
  forward    until movedBy(1.2)
  achieve at(0, 0)
}

# Naive object tracking.
task tracking_step {
  turn_left until objectSpotted(target, center)
  forward   until movedBy(0.20)
}
task naive_tracking {
  loop { tracking_step }
  break when adjacent(front)
}

# Brave patrolling: patrol a triangle until an intruder is seen, then chase it.
task patrol_step {
  goto(0, 0)
  goto(10, 0)
  goto(5, 5)
  break when objectSpotted(intruder, center)
}
task patrol { loop { patrol_step } }
task brave_patrolling { patrol; naive_tracking }
)");
}

// ---- tree shapes ----

TEST(Parser, DumpOfAGuardShowsPrecedence) {
  auto r = parse_clean("task t { forward until a and not b or c }");
  std::string d = dump(*r.tree);
  EXPECT_NE(d.find("      MotorStep\n"
                   "        a name forward\n"
                   "        a space  \n"
                   "        'until' until\n"
                   "        a space  \n"
                   "        OrGuard\n"
                   "          AndGuard\n"
                   "            Atom\n"
                   "              a name a\n"
                   "            a space  \n"
                   "            'and' and\n"
                   "            a space  \n"
                   "            NotGuard\n"
                   "              'not' not\n"
                   "              a space  \n"
                   "              Atom\n"
                   "                a name b\n"
                   "          a space  \n"
                   "          'or' or\n"
                   "          a space  \n"
                   "          Atom\n"
                   "            a name c\n"),
            std::string::npos)
      << d;
}

TEST(Parser, DumpOfAWholeTask) {
  auto r = parse_clean("task p(s = 1) { loop 2 { goto(0, s) } }\n");
  EXPECT_EQ(dump(*r.tree),
            "File\n"
            "  Task\n"
            "    'task' task\n"
            "    a space  \n"
            "    a name p\n"
            "    ParamList\n"
            "      '(' (\n"
            "      Param\n"
            "        a name s\n"
            "        a space  \n"
            "        '=' =\n"
            "        a space  \n"
            "        Value\n"
            "          a number 1\n"
            "      ')' )\n"
            "    a space  \n"
            "    Body\n"
            "      '{' {\n"
            "      a space  \n"
            "      Block\n"
            "        'loop' loop\n"
            "        a space  \n"
            "        Value\n"
            "          a number 2\n"
            "        a space  \n"
            "        Body\n"
            "          '{' {\n"
            "          a space  \n"
            "          CommandStep\n"
            "            a name goto\n"
            "            ValueList\n"
            "              '(' (\n"
            "              Value\n"
            "                a number 0\n"
            "              ',' ,\n"
            "              a space  \n"
            "              Value\n"
            "                a name s\n"
            "              ')' )\n"
            "          a space  \n"
            "          '}' }\n"
            "      a space  \n"
            "      '}' }\n"
            "  the end of the line \\n\n"
            "  the end of the file \n");
}

TEST(Parser, CommentsBetweenStepsBelongToTheBody) {
  auto r = parse_clean("task t {\n  forward # why\n  backward\n}\n");
  Node body = r.tree->root().child(NodeKind::Task).child(NodeKind::Body);
  ASSERT_TRUE(body);
  EXPECT_NE(body.child_token(TokenKind::Comment), UINT32_MAX);
  EXPECT_EQ(body.child_nodes().size(), 2u);
}

TEST(Parser, OperatorAtTheStartOfALineBeginsABlock) {
  auto r = parse_clean("task t {\n  forward until a\n  and { backward }\n}\n");
  Node body = r.tree->root().child(NodeKind::Task).child(NodeKind::Body);
  ASSERT_EQ(body.child_nodes().size(), 2u);
  EXPECT_EQ(body.child_nodes()[1].kind(), NodeKind::Block);
}

// ---- recovery ----

TEST(Parser, FiveMistakesGiveFiveDiagnostics) {
  std::string text =
      "task patrol(side = 1.0) {\n"
      "  forwad until movedBy(side)\n"
      "  turn_left until\n"
      "  goto(1, 2\n"
      "  forward until movedBy(0.2m)\n"
      "  square(2.5)\n"
      "}\n";
  auto r = parse_lossless(text);
  ASSERT_EQ(r.diagnostics.size(), 5u) << rendered(r, text);
  EXPECT_EQ(rendered(r, text),
            "input.task:2:3: error: unknown motor state 'forwad'; did you mean 'forward'?\n"
            "    forwad until movedBy(side)\n"
            "    ^~~~~~\n"
            "input.task:3:18: error: expected a condition after 'until', such as movedBy(0.5) or "
            "clear(front); found the end of the line\n"
            "    turn_left until\n"
            "                   ^\n"
            "input.task:4:12: error: expected ')' to close the arguments of 'goto', opened at 4:7; "
            "found the end of the line\n"
            "    goto(1, 2\n"
            "             ^\n"
            "input.task:5:25: error: '0.2m' is not a number; write plain numbers, units are implied "
            "(metres, degrees, seconds)\n"
            "    forward until movedBy(0.2m)\n"
            "                          ^~~~\n"
            "input.task:6:10: error: give the arguments of 'square' by name, as in: square(side = 2.5)\n"
            "    square(2.5)\n"
            "           ^~~\n");
}

TEST(Parser, AfterABrokenTaskHeaderTheNextTaskIsRead) {
  std::string text = "task t(a b) {}\ntask u { forward until a b }";
  EXPECT_EQ(diagnostics_of(text),
            "input.task:1:10: error: expected ',' between the parameters of task 't'; found 'b'\n"
            "  task t(a b) {}\n"
            "           ^\n"
            "input.task:2:26: error: expected the end of the step, found 'b'; put each step on its "
            "own line or separate steps with ';'\n"
            "  task u { forward until a b }\n"
            "                           ^\n");
}

TEST(Parser, MissingCloseBraceNamesWhereTheTaskBegan) {
  EXPECT_EQ(diagnostics_of("task t {\n  forward\n"),
            "input.task:2:10: error: '}' expected to close task 't' opened at 1:1\n"
            "    forward\n"
            "           ^\n"
            "input.task:1:1: note: task 't' begins here\n");
}

TEST(Parser, ATaskAtTheStartOfALineClosesTheOneLeftOpen) {
  auto r = parse_lossless("task a {\n  forward\ntask b { backward }\n");
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].message, "'}' expected to close task 'a' opened at 1:1");
  size_t tasks = 0;
  for (Node n : r.tree->root().child_nodes()) tasks += n.kind() == NodeKind::Task;
  EXPECT_EQ(tasks, 2u);
}

TEST(Parser, StrayCloseBrace) {
  EXPECT_EQ(diagnostics_of("}\ntask t {}"),
            "input.task:1:1: error: this '}' closes nothing: there is no open task or block here\n"
            "  }\n"
            "  ^\n");
}

TEST(Parser, JunkAtTheTopLevelIsReportedWhereItIs) {
  EXPECT_EQ(diagnostics_of("task t { loop {} }\n  and"),
            "input.task:2:3: error: expected 'task' to begin a task, as in: task patrol { ... }; found "
            "'and'\n"
            "    and\n"
            "    ^~~\n");
}

TEST(Parser, TaskNames) {
  EXPECT_EQ(diagnostics_of("task {}"),
            "input.task:1:6: error: expected the task's name after 'task', as in: task patrol { ... }\n"
            "  task {}\n"
            "       ^\n");
  EXPECT_EQ(diagnostics_of("task loop {}"),
            "input.task:1:6: error: 'loop' is a word of the language and cannot name a task\n"
            "  task loop {}\n"
            "       ^~~~\n");
}

TEST(Parser, ASemicolonEndsAnUnclosedList) {
  // The ';' is a step separator, never part of a list: the steps after it are still read.
  auto r = parse_lossless("task t { goto(; forward until movedBy(1) }");
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].message,
            "expected ')' to close the arguments of 'goto', opened at 1:14; found ';'");
  Node body = r.tree->root().child(NodeKind::Task).child(NodeKind::Body);
  ASSERT_EQ(body.child_nodes().size(), 2u);
  EXPECT_EQ(body.child_nodes()[1].kind(), NodeKind::MotorStep);
}

TEST(Parser, OpenedAtCountsCharactersNotBytes) {
  std::string text = "task t from \"\xC3\xA9\xE2\x82\xAC\" { a(; b(; c( }";
  auto r = parse_lossless(text);
  ASSERT_EQ(r.diagnostics.size(), 3u);
  EXPECT_EQ(r.diagnostics[0].message, "expected ')' to close the arguments of 'a', opened at 1:21; found ';'");
  EXPECT_EQ(r.diagnostics[1].message, "expected ')' to close the arguments of 'b', opened at 1:25; found ';'");
  EXPECT_EQ(r.diagnostics[2].message, "expected ')' to close the arguments of 'c', opened at 1:29; found '}'");
}

TEST(Parser, OpenedAtOnLaterLines) {
  auto r = parse_lossless("task t {\n  a(;\n\tb(\n}");
  ASSERT_EQ(r.diagnostics.size(), 2u);
  EXPECT_EQ(r.diagnostics[0].message, "expected ')' to close the arguments of 'a', opened at 2:4; found ';'");
  EXPECT_EQ(r.diagnostics[1].message,
            "expected ')' to close the arguments of 'b', opened at 3:3; found the end of the line");
}

TEST(Parser, ABranchWithoutAStepAtTheEndOfTheFile) {
  std::string text = "task t { on a ->";
  auto r = parse_lossless(text);
  ASSERT_FALSE(r.diagnostics.empty());
  EXPECT_EQ(r.diagnostics[0].begin, text.size());
  EXPECT_EQ(r.diagnostics[0].end, text.size());
  EXPECT_NE(r.diagnostics[0].message.find("expected a step"), std::string::npos);
}

TEST(Parser, AnOperandStandsOnTheOperatorsLine) {
  // Layout rule 2: the next line's step is not taken as the operand.
  std::string text = "task t {\n  forward until a and\n  backward until b\n}";
  auto r = parse_lossless(text);
  ASSERT_EQ(r.diagnostics.size(), 1u) << rendered(r, text);
  EXPECT_EQ(rendered(r, text),
            "input.task:2:22: error: expected a condition after 'and'; found the end of the line\n"
            "    forward until a and\n"
            "                       ^\n");
}

// ---- nesting limits ----

TEST(Parser, NestingUpToTheLimitIsRead) {
  parse_clean("task t { " + repeat("loop { ", kMaxNesting) + repeat("} ", kMaxNesting) + "}");
  parse_clean("task t { forward until " + repeat("not ", kMaxNesting) + "a }");
}

TEST(Parser, TooDeepBlockIsReportedAtItsKeyword) {
  std::string text = "task t {\n" + repeat("loop {\n", kMaxNesting + 1) + repeat("}\n", kMaxNesting + 2);
  auto r = parse_lossless(text);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  LineCol at = SourceText("input.task", text).locate(r.diagnostics[0].begin);
  EXPECT_EQ(at.line, kMaxNesting + 2u);
  EXPECT_EQ(at.column, 1u);
  EXPECT_EQ(r.diagnostics[0].message,
            "blocks or conditions are nested more than 200 deep here; spbd reads at most that many levels");
}

TEST(Parser, LongAndOrChainsCountAsNesting) {
  // (a and b) and c ... nests to the left: a chain is as deep in the tree as it is long.
  parse_clean("task t { forward until a" + repeat(" and a", kMaxNesting) + " }");
  parse_clean("task t { forward until a" + repeat(" or a", kMaxNesting) + " }");
  for (std::string op : {" and a", " or a"}) {
    std::string text = "task t { forward until a" + repeat(op, kMaxNesting + 1) + " }";
    auto r = parse_lossless(text);
    ASSERT_EQ(r.diagnostics.size(), 1u);
    EXPECT_EQ(r.diagnostics[0].begin, 24 + kMaxNesting * op.size() + 1);
  }
}

TEST(Parser, DiagnosticsAreCapped) {
  auto r = parse_lossless("task t {\n" + repeat("  forward until\n", 500) + "}\n");
  ASSERT_EQ(r.diagnostics.size(), kMaxDiagnostics + 1);
  EXPECT_EQ(r.diagnostics.back().message, "too many errors; fix the ones above first");
  for (size_t i = 1; i < r.diagnostics.size(); ++i)
    EXPECT_LE(r.diagnostics[i - 1].begin, r.diagnostics[i].begin);
}

}  // namespace
}  // namespace spbd::syntax
