// Unit tests of the edits: each applied to a file full of comments (tests/edits/commented.task),
// checking that only the intended lines differ, that the result parses, and that undo
// restores the bytes exactly.
#include "spbd/syntax/edit.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "spbd/syntax/parser.h"

namespace spbd::syntax {
namespace {

std::string fixture() {
  std::ifstream in(SPBD_SOURCE_DIR "/tests/edits/commented.task", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::string line;
  std::istringstream in(s);
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

// The lines that differ: what the old text had between the lines both share at the top
// and at the bottom, and what the new text has there.
struct LineDiff {
  std::vector<std::string> removed, added;
  bool operator==(const LineDiff&) const = default;
};
std::ostream& operator<<(std::ostream& os, const LineDiff& d) {
  for (const auto& l : d.removed) os << "\n-" << l;
  for (const auto& l : d.added) os << "\n+" << l;
  return os;
}
LineDiff line_diff(const std::string& a, const std::string& b) {
  std::vector<std::string> x = split_lines(a), y = split_lines(b);
  size_t pre = 0;
  while (pre < x.size() && pre < y.size() && x[pre] == y[pre]) ++pre;
  size_t suf = 0;
  while (suf < x.size() - pre && suf < y.size() - pre && x[x.size() - 1 - suf] == y[y.size() - 1 - suf]) ++suf;
  return {{x.begin() + static_cast<long>(pre), x.end() - static_cast<long>(suf)},
          {y.begin() + static_cast<long>(pre), y.end() - static_cast<long>(suf)}};
}

Edit make(EditOp op, std::string task, std::string step = {}) {
  Edit e;
  e.op = op;
  e.task = std::move(task);
  e.step = std::move(step);
  return e;
}
Edit with_atom(EditOp op, std::string task, std::string step, std::string atom) {
  Edit e = make(op, std::move(task), std::move(step));
  e.atom = std::move(atom);
  return e;
}

// Applies the edit, which must succeed; checks the result parses and undo restores.
std::string applied(const std::string& text, const Edit& e) {
  EditOutcome o = apply_edit(text, e);
  EXPECT_TRUE(o.ok()) << o.error.message;
  if (!o.ok()) return text;
  const EditResult& r = *o.result;
  ParseResult p = parse(r.text);
  EXPECT_TRUE(p.ok()) << r.text;
  EXPECT_EQ(print(*p.tree), r.text);
  EXPECT_EQ(text.substr(0, r.change.offset) + r.change.inserted +
                text.substr(r.change.offset + r.change.removed.size()),
            r.text);
  EditOutcome back = apply_change(r.text, r.undo);
  EXPECT_TRUE(back.ok());
  if (back.ok()) {
    EXPECT_EQ(back.result->text, text) << "undo does not restore the bytes";
  }
  EXPECT_FALSE(r.summary.empty());
  return r.text;
}

LineDiff diff_of(const Edit& e, const std::string& text = fixture()) { return line_diff(text, applied(text, e)); }

// The message of a refused edit, with the file unchanged.
std::string refusal(const std::string& text, const Edit& e) {
  EditOutcome o = apply_edit(text, e);
  EXPECT_FALSE(o.ok());
  return o.error.message;
}

Edit insertion(std::string task, std::string step, std::string text);
Edit guard_edit(EditOp op, std::string task, std::string step, std::string guard);

const std::string kFirst =
    "  forward until movedBy(1.02) @(1.02, 0.00, 0) guessed seen { at(1.02, 0.00) orientation(0) clear(front) }"
    "   # guess: distance";

TEST(Edit, ChooseMovesAnAtomFromSeenIntoTheGuardAndDropsTheGuess) {
  EXPECT_EQ(diff_of(with_atom(EditOp::Choose, "demo_1", "1", "at(1.02, 0.0)")),
            (LineDiff{{kFirst},
                      {"  forward until movedBy(1.02) and at(1.02, 0.00) @(1.02, 0.00, 0) seen { orientation(0) "
                       "clear(front) }   # guess: distance"}}));
}

TEST(Edit, ChooseTheOnlySeenAtomRemovesSeen) {
  EXPECT_EQ(diff_of(with_atom(EditOp::Choose, "demo_1", "2", "orientation")),
            (LineDiff{{"  turn_left until turnedBy(90) @(1.02, 0.00, 90) guessed seen { orientation(90) }"},
                      {"  turn_left until turnedBy(90) and orientation(90) @(1.02, 0.00, 90)"}}));
}

TEST(Edit, ChooseAddsUntilToAStepWithoutAGuard) {
  std::string text = "task t {\n  forward @(1, 0, 0) seen { clear(front) }  # go\n}\n";
  EXPECT_EQ(diff_of(with_atom(EditOp::Choose, "t", "1", "clear(front)"), text),
            (LineDiff{{"  forward @(1, 0, 0) seen { clear(front) }  # go"}, {"  forward until clear(front) @(1, 0, 0)  # go"}}));
}

TEST(Edit, ChooseIntoAnOrGuardKeepsItsMeaning) {
  std::string text = fixture() + "\ntask t {\n  forward until a or b seen { clear(front) }\n}\n";
  EXPECT_EQ(diff_of(with_atom(EditOp::Choose, "t", "1", "clear(front)"), text),
            (LineDiff{{"  forward until a or b seen { clear(front) }"}, {"  forward until (a or b) and clear(front)"}}));
}

TEST(Edit, GuessedNextToTheGuardAndSeen) {
  std::string text = "task t {\n  forward until a guessed seen { b }\n  forward until a guessed\n}\n";
  EXPECT_EQ(applied(text, with_atom(EditOp::Choose, "t", "1", "b")),
            "task t {\n  forward until a and b\n  forward until a guessed\n}\n");
  EXPECT_EQ(applied(text, with_atom(EditOp::Unchoose, "t", "1", "a")),
            "task t {\n  forward seen { b a }\n  forward until a guessed\n}\n");
  EXPECT_EQ(applied(text, with_atom(EditOp::Unchoose, "t", "2", "a")),
            "task t {\n  forward until a guessed seen { b }\n  forward seen { a }\n}\n");
}

TEST(Edit, FragmentsMustBeWhole) {
  std::string text = fixture();
  EXPECT_EQ(refusal(text, with_atom(EditOp::Add, "demo_1", "3", "clear(front) @(1, 2, 3)")),
            "'clear(front) @(1, 2, 3)' is not a predicate; write one as in: at(1.02, 0.00) or clear(front)");
  EXPECT_EQ(refusal(text, with_atom(EditOp::Add, "demo_1", "3", "clear(front) # why")),
            "'clear(front) # why' is not a predicate; write one as in: at(1.02, 0.00) or clear(front)");
  EXPECT_EQ(refusal(text, insertion("demo_1", "3", "neutral # wait")),
            "'neutral # wait' is not one step; write one as in: forward until movedBy(1.0)");
  EXPECT_EQ(refusal(text, insertion("demo_1", "3", "neutral }")),
            "'neutral }' is not one step; write one as in: forward until movedBy(1.0)");
  EXPECT_EQ(refusal(text, guard_edit(EditOp::SetBreak, "demo_1", "", "a }  task x { b")),
            "'a }  task x { b' is not a condition; write one as in: adjacent(front) or (clear(front) and near(robot, _))");
  EXPECT_NE(refusal(text, insertion("demo_1", "", "neutral")).find("say where the new step goes"), std::string::npos);
}

TEST(Edit, UnchooseMovesTheGuardIntoSeen) {
  EXPECT_EQ(diff_of(with_atom(EditOp::Unchoose, "demo_1", "1", "movedBy")),
            (LineDiff{{kFirst},
                      {"  forward @(1.02, 0.00, 0) seen { at(1.02, 0.00) orientation(0) clear(front) movedBy(1.02) }"
                       "   # guess: distance"}}));
}

TEST(Edit, UnchooseOneOperandKeepsTheOthers) {
  std::string text = "task t {\n  forward until not clear(front) and movedBy(1) or at(1, 2)\n}\n";
  EXPECT_EQ(diff_of(with_atom(EditOp::Unchoose, "t", "1", "clear(front)"), text),
            (LineDiff{{"  forward until not clear(front) and movedBy(1) or at(1, 2)"},
                      {"  forward until movedBy(1) or at(1, 2) seen { clear(front) }"}}));
  EXPECT_EQ(diff_of(with_atom(EditOp::Unchoose, "t", "1", "at"), text),
            (LineDiff{{"  forward until not clear(front) and movedBy(1) or at(1, 2)"},
                      {"  forward until not clear(front) and movedBy(1) seen { at(1, 2) }"}}));
}

TEST(Edit, AcceptDropsGuessed) {
  EXPECT_EQ(diff_of(make(EditOp::Accept, "demo_1", "2")),
            (LineDiff{{"  turn_left until turnedBy(90) @(1.02, 0.00, 90) guessed seen { orientation(90) }"},
                      {"  turn_left until turnedBy(90) @(1.02, 0.00, 90) seen { orientation(90) }"}}));
  EXPECT_EQ(diff_of(make(EditOp::Accept, "demo_1", "5")),
            (LineDiff{{"  achieve at(0, 0) guessed   # home"}, {"  achieve at(0, 0)   # home"}}));
  EXPECT_EQ(refusal(fixture(), make(EditOp::Accept, "demo_1", "3")), "step 3 of 'demo_1' has no guessed guard to accept");
}

TEST(Edit, SetArgsInTheGuardInSeenAndOfAGoal) {
  Edit e = with_atom(EditOp::SetArgs, "demo_1", "1", "movedBy(1.02)");
  e.args = "1.0";
  EXPECT_EQ(diff_of(e), (LineDiff{{kFirst},
                                  {"  forward until movedBy(1.0) @(1.02, 0.00, 0) seen { at(1.02, 0.00) orientation(0) "
                                   "clear(front) }   # guess: distance"}}));
  e.atom = "clear";
  e.args = "clear(left)";
  EXPECT_EQ(diff_of(e), (LineDiff{{kFirst},
                                  {"  forward until movedBy(1.02) @(1.02, 0.00, 0) guessed seen { at(1.02, 0.00) "
                                   "orientation(0) clear(left) }   # guess: distance"}}));
  Edit goal = with_atom(EditOp::SetArgs, "demo_1", "5", "at");
  goal.args = "1, -2";
  EXPECT_EQ(diff_of(goal), (LineDiff{{"  achieve at(0, 0) guessed   # home"}, {"  achieve at(1, -2)   # home"}}));
  goal.args = "1, ";
  EXPECT_NE(refusal(fixture(), goal).find("is not a predicate"), std::string::npos);
}

TEST(Edit, AddAPredicateThatWasNotObserved) {
  EXPECT_EQ(diff_of(with_atom(EditOp::Add, "demo_1", "3", "clear(front)")),
            (LineDiff{{"  forward until adjacent(front) @(1.02, 1.50, 90) seen { near(robot, box) clear(left) }"},
                      {"  forward until adjacent(front) and clear(front) @(1.02, 1.50, 90) seen { near(robot, box) "
                       "clear(left) }"}}));
  EXPECT_EQ(refusal(fixture(), with_atom(EditOp::Add, "demo_1", "3", "clear(left)")),
            "step 3 of 'demo_1' saw clear(left): choose it instead (choose demo_1 3 \"clear(left)\")");
}

TEST(Edit, DiscardRemovesTheStepsLineAndKeepsTheCommentAbove) {
  EXPECT_EQ(diff_of(make(EditOp::Discard, "demo_1", "3")),
            (LineDiff{{"  forward until adjacent(front) @(1.02, 1.50, 90) seen { near(robot, box) clear(left) }"}, {}}));
  EXPECT_EQ(diff_of(make(EditOp::Discard, "demo_1", "5")), (LineDiff{{"  achieve at(0, 0) guessed   # home"}, {}}));
  EXPECT_EQ(diff_of(make(EditOp::Discard, "demo_1", "4.2")),
            (LineDiff{{"    turn_right until turnedBy(90) @(0, 0, 0) seen { clear(front) }"}, {}}));
}

TEST(Edit, DiscardAStepThatSharesItsLine) {
  EXPECT_EQ(diff_of(make(EditOp::Discard, "patrol", "1")),
            (LineDiff{{"  goto(0, 0); goto(10, 0)   # two legs"}, {"  goto(10, 0)   # two legs"}}));
  EXPECT_EQ(diff_of(make(EditOp::Discard, "patrol", "2")),
            (LineDiff{{"  goto(0, 0); goto(10, 0)   # two legs"}, {"  goto(0, 0)   # two legs"}}));
  std::string one_line = "task t { forward; backward }\n";
  EXPECT_EQ(applied(one_line, make(EditOp::Discard, "t", "1")), "task t { backward }\n");
  EXPECT_EQ(applied(one_line, make(EditOp::Discard, "t", "2")), "task t { forward }\n");
  EXPECT_EQ(applied("task t { forward }\n", make(EditOp::Discard, "t", "1")), "task t { }\n");
}

Edit insertion(std::string task, std::string step, std::string text) {
  Edit e = make(EditOp::Insert, std::move(task), std::move(step));
  e.text = std::move(text);
  return e;
}

TEST(Edit, InsertAStepAboveTheCommentsOfTheStepItPrecedes) {
  std::string text = fixture();
  std::string out = applied(text, insertion("demo_1", "3", "backward until movedBy(0.2) @(1, 1, 90)"));
  EXPECT_EQ(line_diff(text, out), (LineDiff{{}, {"  backward until movedBy(0.2) @(1, 1, 90)"}}));
  EXPECT_NE(out.find("  backward until movedBy(0.2) @(1, 1, 90)\n  # a stop in front of the box\n"), std::string::npos);
}

TEST(Edit, InsertLastAndIntoANestedBlock) {
  std::string text = fixture();
  std::string last = applied(text, insertion("demo_1", "6", "neutral"));
  EXPECT_NE(last.find("  achieve at(0, 0) guessed   # home\n  neutral\n}"), std::string::npos);
  std::string nested = applied(text, insertion("demo_1", "4.3", "neutral"));
  EXPECT_NE(nested.find("seen { clear(front) }\n    neutral\n  }"), std::string::npos);
  std::string block = applied(text, insertion("demo_1", "1", "loop 2 {\n  neutral\n}"));
  EXPECT_NE(block.find("{\n  loop 2 {\n    neutral\n  }\n  # the first stroke"), std::string::npos);
  EXPECT_EQ(applied("task t { forward; backward }\n", insertion("t", "2", "neutral")), "task t { forward; neutral; backward }\n");
  EXPECT_EQ(applied("task t { forward }\n", insertion("t", "2", "neutral")), "task t { forward; neutral }\n");
  EXPECT_EQ(applied("task t {}\n", insertion("t", "1", "neutral")), "task t { neutral }\n");
  EXPECT_EQ(applied("task t {\n}\n", insertion("t", "1", "neutral")), "task t {\n  neutral\n}\n");
  EXPECT_EQ(refusal(text, insertion("demo_1", "7", "neutral")), "there are 5 steps there; a new step can be step 1 to 6");
  EXPECT_EQ(refusal(text, insertion("demo_1", "2", "neutral neutral")),
            "'neutral neutral' is not one step; write one as in: forward until movedBy(1.0)");
}

Edit guard_edit(EditOp op, std::string task, std::string step, std::string guard) {
  Edit e = make(op, std::move(task), std::move(step));
  e.guard = std::move(guard);
  return e;
}

TEST(Edit, SetABreakOnATaskAndOnABlock) {
  std::string text = fixture();
  std::string out = applied(text, guard_edit(EditOp::SetBreak, "demo_1", "", "adjacent(front)"));
  EXPECT_EQ(line_diff(text, out), (LineDiff{{}, {"  break when adjacent(front)"}}));
  EXPECT_NE(out.find("# home\n  break when adjacent(front)\n}"), std::string::npos);
  Edit negated = guard_edit(EditOp::SetBreak, "demo_1", "4", "clear(front) and clear(left)");
  negated.negate = true;
  out = applied(text, negated);
  EXPECT_EQ(line_diff(text, out), (LineDiff{{}, {"    break when not (clear(front) and clear(left))"}}));
  EXPECT_EQ(diff_of(guard_edit(EditOp::SetBreak, "patrol", "", "adjacent(front)")),
            (LineDiff{{"  break when objectSpotted(intruder, center)"}, {"  break when adjacent(front)"}}));
  EXPECT_EQ(applied("task t { forward }\n", guard_edit(EditOp::SetBreak, "t", "", "a")), "task t { forward; break when a }\n");
  EXPECT_EQ(refusal(text, guard_edit(EditOp::SetBreak, "demo_1", "1", "a")),
            "step 1 of 'demo_1' is not a block; a break or branch goes on a task or a block");
  EXPECT_EQ(refusal(text, guard_edit(EditOp::SetBreak, "demo_1", "", "a and")),
            "'a and' is not a condition; write one as in: adjacent(front) or (clear(front) and near(robot, _))");
}

TEST(Edit, RemoveABreak) {
  EXPECT_EQ(diff_of(guard_edit(EditOp::RemoveBreak, "patrol", "", "")),
            (LineDiff{{"  break when objectSpotted(intruder, center)"}, {}}));
  EXPECT_EQ(diff_of(guard_edit(EditOp::RemoveBreak, "patrol", "", "objectSpotted(intruder,center)")),
            (LineDiff{{"  break when objectSpotted(intruder, center)"}, {}}));
  EXPECT_EQ(refusal(fixture(), guard_edit(EditOp::RemoveBreak, "demo_1", "", "")), "task 'demo_1' has no break condition");
}

TEST(Edit, AddAndRemoveABranch) {
  std::string text = fixture();
  Edit e = guard_edit(EditOp::AddBranch, "patrol", "", "adjacent(front)");
  e.handler = "patrol_step";
  std::string out = applied(text, e);
  EXPECT_EQ(line_diff(text, out), (LineDiff{{}, {"  on adjacent(front) -> patrol_step"}}));
  EXPECT_EQ(line_diff(out, applied(out, guard_edit(EditOp::RemoveBranch, "patrol", "", ""))),
            (LineDiff{{"  on adjacent(front) -> patrol_step"}, {}}));
  EXPECT_EQ(applied(out, guard_edit(EditOp::RemoveBranch, "patrol", "", "")), text);
}

Edit combination(std::string how, std::string name, std::vector<std::string> tasks) {
  Edit e = make(EditOp::Combine, "");
  e.how = std::move(how);
  e.name = std::move(name);
  e.tasks = std::move(tasks);
  return e;
}

TEST(Edit, CombineTasksAfterTheLastOfThem) {
  std::string text = fixture();
  EXPECT_EQ(diff_of(combination("loop", "patrol_forever", {"patrol"})),
            (LineDiff{{}, {"task patrol_forever {", "  loop {", "    patrol", "  }", "}", ""}}));
  std::string both = applied(text, combination("and", "both", {"patrol_step", "demo_1"}));
  EXPECT_TRUE(both.ends_with("  turn_left until turnedBy(45) or clear(front)\n}\n\ntask both {\n  patrol_step\n  demo_1\n}\n"))
      << both;
  std::string either = applied(text, combination("or", "either", {"demo_1", "patrol"}));
  EXPECT_NE(either.find("  break when objectSpotted(intruder, center)\n}\n\ntask either {\n  or {\n    demo_1\n    patrol\n  }\n}\n"
                        "\ntask patrol_step"),
            std::string::npos);
  EXPECT_EQ(refusal(text, combination("and", "patrol", {"demo_1", "patrol_step"})), "there is already a task 'patrol'");
  EXPECT_EQ(refusal(text, combination("and", "x", {"demo_1"})), "'and' combines two tasks or more");
  EXPECT_EQ(refusal(text, combination("both", "x", {"demo_1"})), "tasks are combined with 'and', 'or' or 'loop'; found 'both'");
  EXPECT_EQ(refusal(text, combination("loop", "x", {"demo_2"})), "there is no task 'demo_2' in this file; did you mean 'demo_1'?");
}

Edit parameterize(std::string task, std::string step, std::string atom, std::string name, int arg = 0) {
  Edit e = with_atom(EditOp::Parameterize, std::move(task), std::move(step), std::move(atom));
  e.name = std::move(name);
  e.arg = arg;
  return e;
}

TEST(Edit, TurnALiteralIntoAParameter) {
  EXPECT_EQ(diff_of(parameterize("demo_1", "1", "movedBy", "distance")),
            (LineDiff{{"task demo_1 from \"demos/demo_1.json\" {", "  # the first stroke, to the door", kFirst},
                      {"task demo_1(distance = 1.02) from \"demos/demo_1.json\" {", "  # the first stroke, to the door",
                       "  forward until movedBy(distance) @(1.02, 0.00, 0) guessed seen { at(1.02, 0.00) "
                       "orientation(0) clear(front) }   # guess: distance"}}));
  EXPECT_EQ(diff_of(parameterize("patrol", "2", "goto", "far", 1)),
            (LineDiff{{"task patrol(speed = 1) {", "  goto(0, 0); goto(10, 0)   # two legs"},
                      {"task patrol(speed = 1, far = 10) {", "  goto(0, 0); goto(far, 0)   # two legs"}}));
  EXPECT_EQ(applied("task t() { forward until movedBy(2) }\n", parameterize("t", "1", "movedBy(2)", "d")),
            "task t(d = 2) { forward until movedBy(d) }\n");
  EXPECT_EQ(refusal(fixture(), parameterize("patrol", "1", "goto", "speed", 1)), "task 'patrol' already has a parameter 'speed'");
  EXPECT_EQ(refusal(fixture(), parameterize("patrol", "1", "goto", "x")),
            "goto has 2 numbers; say which argument becomes the parameter (1, 2, ...)");
  EXPECT_EQ(refusal(fixture(), parameterize("demo_1", "3", "adjacent", "front", 1)),
            "'front' already stands for something in task 'demo_1' (a symbol or an object); choose another name");
  EXPECT_NE(refusal(fixture(), parameterize("demo_1", "1", "movedBy", "until")).find("cannot name a parameter"), std::string::npos);
}

// A literal in a call's arguments (Section VIII-B: the square drawn at another size):
// the calling task gets the parameter, the call passes it on.
TEST(Edit, TurnACallsArgumentIntoAParameter) {
  const std::string text =
      "task square(side = 1.0) {\n  forward until movedBy(side)\n}\n\n"
      "task two_squares {\n  square   # the small one\n  square(side = 2.5)   # the big one\n}\n";
  EXPECT_EQ(line_diff(text, applied(text, parameterize("two_squares", "2", "square", "big"))),
            (LineDiff{{"task two_squares {", "  square   # the small one", "  square(side = 2.5)   # the big one"},
                      {"task two_squares(big = 2.5) {", "  square   # the small one",
                       "  square(side = big)   # the big one"}}));
  EXPECT_EQ(applied("task t {\n  box(width = 2, depth = 3)\n}\n", parameterize("t", "1", "box", "depth", 2)),
            "task t(depth = 3) {\n  box(width = 2, depth = depth)\n}\n");
  EXPECT_EQ(refusal("task t {\n  box(width = 2, depth = 3)\n}\n", parameterize("t", "1", "box", "x")),
            "box has 2 numbers; say which argument becomes the parameter (1, 2, ...)");
  EXPECT_EQ(refusal(text, parameterize("two_squares", "1", "square", "side")),
            "square has no arguments; there is no literal to turn into a parameter");
}

TEST(Edit, RenameATaskAndItsCalls) {
  Edit e = make(EditOp::Rename, "patrol_step");
  e.name = "leg";
  EXPECT_EQ(diff_of(e), (LineDiff{{"  patrol_step", "  break when objectSpotted(intruder, center)", "}", "",
                                   "task patrol_step {"},
                                  {"  leg", "  break when objectSpotted(intruder, center)", "}", "", "task leg {"}}));
  e.name = "demo_1";
  EXPECT_EQ(refusal(fixture(), e), "there is already a task 'demo_1'");
  e.name = "forward";
  EXPECT_EQ(refusal(fixture(), e), "'forward' is a motor state or a command; a task named so could never be called");
}

// A stop at a pointed place compiles to a goal; the user meant the run that ended there.
TEST(Edit, MotorTurnsAGoalIntoTheRunThatReachedIt) {
  Edit e = make(EditOp::Motor, "demo_1", "5");
  e.name = "forward";
  EXPECT_EQ(diff_of(e), (LineDiff{{"  achieve at(0, 0) guessed   # home"}, {"  forward seen { at(0, 0) }   # home"}}));
  const std::string shown =
      "task t from \"t.json\" {\n"
      "  achieve at(0.25, 0.24) @(0.22, 0.27, 130) guessed seen { clear(front) movedBy(0.27) }  # the tap\n"
      "}\n";
  std::string driven = applied(shown, e = [] {
    Edit m = make(EditOp::Motor, "t", "1");
    m.name = "forward";
    return m;
  }());
  EXPECT_EQ(driven, "task t from \"t.json\" {\n"
                    "  forward @(0.22, 0.27, 130) seen { clear(front) movedBy(0.27) at(0.25, 0.24) }  # the tap\n"
                    "}\n");
  // Then the guard is chosen among what was seen, as for any motor step.
  EXPECT_EQ(applied(driven, with_atom(EditOp::Choose, "t", "1", "movedBy")),
            "task t from \"t.json\" {\n"
            "  forward until movedBy(0.27) @(0.22, 0.27, 130) seen { clear(front) at(0.25, 0.24) }  # the tap\n"
            "}\n");
  e.name = "sideways";
  EXPECT_NE(refusal(shown, e).find("'sideways' is not a motor state"), std::string::npos);
  Edit not_a_goal = make(EditOp::Motor, "demo_1", "1");
  not_a_goal.name = "forward";
  EXPECT_NE(refusal(fixture(), not_a_goal).find("step 1 of 'demo_1' is not a goal step"), std::string::npos);
}

TEST(Edit, CrlfLinesStayCrlf) {
  std::string lf = fixture(), crlf;
  for (char c : lf) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  for (const Edit& e : {insertion("demo_1", "3", "neutral"), insertion("demo_1", "4.3", "loop {\n  neutral\n}"),
                        combination("loop", "again", {"patrol"}), make(EditOp::Discard, "demo_1", "3"),
                        guard_edit(EditOp::SetBreak, "demo_1", "", "adjacent(front)")}) {
    std::string out = applied(crlf, e);
    size_t bare = 0;
    for (size_t i = 0; i < out.size(); ++i) bare += out[i] == '\n' && (i == 0 || out[i - 1] != '\r');
    EXPECT_EQ(bare, 0u) << edit_op_name(e.op) << ": lines ending in a bare LF";
  }
}

TEST(Edit, AddressesThatDoNotExist) {
  std::string text = fixture();
  EXPECT_EQ(refusal(text, make(EditOp::Discard, "demo_1", "9")), "task 'demo_1' has 5 steps; there is no step 9");
  EXPECT_EQ(refusal(text, make(EditOp::Discard, "demo_1", "4.7")), "step 4 of 'demo_1' has 2 steps; there is no step 4.7");
  EXPECT_EQ(refusal(text, make(EditOp::Discard, "demo_1", "1.1")), "step 1 of 'demo_1' is not a block, so it has no step 1.1");
  EXPECT_EQ(refusal(text, make(EditOp::Discard, "demo_1", "x")),
            "'x' is not a step: write its number, as in 3, or 3.2 for the second step of the block that is step 3");
  EXPECT_EQ(refusal(text, make(EditOp::Discard, "nothing", "1")),
            "there is no task 'nothing' in this file; its tasks are demo_1, patrol, patrol_step");
  EXPECT_EQ(refusal(text, with_atom(EditOp::Choose, "demo_1", "1", "near(robot, box)")),
            "step 1 of 'demo_1' did not see near(robot, box); it saw at(1.02, 0.00) orientation(0) clear(front) "
            "(to add a predicate that was not observed, use add)");
  EXPECT_EQ(refusal(text, with_atom(EditOp::Choose, "demo_1", "5", "at")),
            "step 5 of 'demo_1' is not a motor step (such as forward until movedBy(1.0)), so it has no guard to edit");
  EXPECT_EQ(refusal(text, with_atom(EditOp::Choose, "demo_1", "1", "movedBy")),
            "step 1 of 'demo_1' already waits for movedBy in its guard");
  EXPECT_EQ(refusal(text, with_atom(EditOp::Unchoose, "demo_1", "1", "clear")),
            "step 1 of 'demo_1' does not wait for clear; its guard has movedBy(1.02)");
  // The step is found, so the message points at it.
  EditOutcome o = apply_edit(text, make(EditOp::Discard, "demo_1", "9"));
  EXPECT_TRUE(o.at_text);
  EXPECT_EQ(text.substr(o.error.begin, o.error.end - o.error.begin), "demo_1");
}

TEST(Edit, AnAmbiguousAtomIsRefused) {
  std::string text = "task t {\n  forward until at(1, 2) or at(3, 4)\n}\n";
  EXPECT_EQ(refusal(text, with_atom(EditOp::Unchoose, "t", "1", "at")),
            "'at' could be any of at(1, 2), at(3, 4); write its arguments too");
  EXPECT_EQ(diff_of(with_atom(EditOp::Unchoose, "t", "1", "at(3.0, 4)"), text),
            (LineDiff{{"  forward until at(1, 2) or at(3, 4)"}, {"  forward until at(1, 2) seen { at(3, 4) }"}}));
}

TEST(Edit, TextWithSyntaxErrorsIsRefusedWithItsFirstDiagnostic) {
  std::string text = "task t {\n  forward until\n  goto(1,\n}\n";
  EditOutcome o = apply_edit(text, make(EditOp::Discard, "t", "1"));
  ASSERT_FALSE(o.ok());
  EXPECT_TRUE(o.at_text);
  EXPECT_EQ(o.error.message, parse(text).diagnostics[0].message);
}

TEST(Edit, ReplaceIsRefusedWhenTheTextChanged) {
  std::string text = fixture();
  EditOutcome o = apply_edit(text, insertion("demo_1", "2", "neutral"));
  ASSERT_TRUE(o.ok());
  EXPECT_FALSE(apply_change(text, o.result->undo).ok());  // the undo is for the new text
  EXPECT_TRUE(apply_edit(o.result->text, replace_edit(o.result->undo)).ok());
}

TEST(Edit, CommandForm) {
  ParsedEdit p = parse_edit_command({"choose", "demo_1", "3", "at(1.02, 0.00)"});
  ASSERT_TRUE(p.edit) << p.error;
  EXPECT_EQ(p.edit->op, EditOp::Choose);
  EXPECT_EQ(p.edit->step, "3");
  EXPECT_EQ(p.edit->atom, "at(1.02, 0.00)");
  p = parse_edit_command({"break_not", "t", "2.1", "clear(front)"});
  ASSERT_TRUE(p.edit) << p.error;
  EXPECT_TRUE(p.edit->negate);
  EXPECT_EQ(p.edit->step, "2.1");
  EXPECT_EQ(p.edit->guard, "clear(front)");
  p = parse_edit_command({"break", "t", "clear(front)"});
  ASSERT_TRUE(p.edit);
  EXPECT_EQ(p.edit->step, "");
  p = parse_edit_command({"combine", "loop", "forever", "a", "b"});
  ASSERT_TRUE(p.edit);
  EXPECT_EQ(p.edit->tasks, (std::vector<std::string>{"a", "b"}));
  p = parse_edit_command({"param", "t", "1", "goto", "x", "2"});
  ASSERT_TRUE(p.edit);
  EXPECT_EQ(p.edit->arg, 2);
  EXPECT_EQ(parse_edit_command({"choose", "demo_1"}).error,
            "usage: choose TASK STEP ATOM   (example: choose demo_1 3 \"at(1.02, 0.00)\")");
  EXPECT_EQ(parse_edit_command({"chose"}).error.substr(0, 40), "unknown edit 'chose'; the edits are:\n  c");
  EXPECT_FALSE(parse_edit_command({"param", "t", "1", "goto", "x", "0"}).edit);
  p = parse_edit_command({"motor", "t", "2", "forward"});
  ASSERT_TRUE(p.edit) << p.error;
  EXPECT_EQ(p.edit->op, EditOp::Motor);
  EXPECT_EQ(p.edit->name, "forward");
  EXPECT_EQ(parse_edit_command({"motor", "t", "2"}).error,
            "usage: motor TASK STEP STATE   (example: motor demo_1 2 forward)");
}

TEST(Edit, HunkShowsTheLinesChanged) {
  std::string text = fixture();
  EditOutcome o = apply_edit(text, make(EditOp::Accept, "demo_1", "2"));
  ASSERT_TRUE(o.ok());
  EXPECT_EQ(change_hunk(text, o.result->change, "f.task"),
            "--- f.task\n+++ f.task\n@@ -8,1 +8,1 @@\n"
            "-  turn_left until turnedBy(90) @(1.02, 0.00, 90) guessed seen { orientation(90) }\n"
            "+  turn_left until turnedBy(90) @(1.02, 0.00, 90) seen { orientation(90) }\n");
  o = apply_edit(text, make(EditOp::Discard, "demo_1", "3"));
  ASSERT_TRUE(o.ok());
  EXPECT_EQ(change_hunk(text, o.result->change, "f.task"),
            "--- f.task\n+++ f.task\n@@ -10,1 +10,0 @@\n"
            "-  forward until adjacent(front) @(1.02, 1.50, 90) seen { near(robot, box) clear(left) }\n");
}

}  // namespace
}  // namespace spbd::syntax
