// Unit tests of check(): the program model it builds, in SI units, and what it reports.
#include "spbd/program/program.h"

#include <gtest/gtest.h>

#include <numbers>

#include "spbd/syntax/parser.h"

namespace spbd::program {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

CheckResult checked(const std::string& text) {
  CheckResult r = check_text(text);
  EXPECT_EQ(syntax::print(*r.program.tree), text);
  return r;
}

std::vector<std::string> messages(const CheckResult& r) {
  std::vector<std::string> out;
  for (const auto& d : r.diagnostics) out.push_back(d.message);
  return out;
}

TEST(Check, BuildsMotorStepsWithGuardsInSIUnits) {
  CheckResult r = checked("task t {\n  forward until movedBy(0.5)\n  turn_left until turnedBy(90)\n  neutral\n}\n");
  ASSERT_TRUE(r.ok()) << messages(r)[0];
  const Task* t = r.program.find("t");
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->body.steps.size(), 3u);
  const Step& fwd = t->body.steps[0];
  EXPECT_EQ(fwd.kind, Step::Kind::Motor);
  EXPECT_EQ(fwd.motor, MotorState::Forward);
  ASSERT_TRUE(fwd.until.has_value());
  EXPECT_EQ(fwd.until->predicate, "movedBy");
  EXPECT_DOUBLE_EQ(fwd.until->args[0].number, 0.5);
  EXPECT_NEAR(t->body.steps[1].until->args[0].number, 90 * kDeg, 1e-12);  // degrees in, radians inside
  EXPECT_EQ(t->body.steps[1].until->args[0].text, "90");
  EXPECT_FALSE(t->body.steps[2].until.has_value());
}

TEST(Check, FlattensChainsOfAndAndKeepsParentheses) {
  CheckResult r = checked("task t { forward until clear(front) and clear(left) and (clear(right) or not clear(back)) }");
  ASSERT_TRUE(r.ok());
  const Guard& g = *r.program.tasks[0].body.steps[0].until;
  EXPECT_EQ(g.kind, Guard::Kind::And);
  ASSERT_EQ(g.operands.size(), 3u);
  EXPECT_EQ(g.operands[2].kind, Guard::Kind::Or);
  EXPECT_EQ(g.operands[2].operands[1].kind, Guard::Kind::Not);
  EXPECT_EQ(g.operands[2].operands[1].operands[0].args[0].text, "back");
  EXPECT_EQ(g.operands[2].operands[1].operands[0].args[0].kind, Value::Kind::Symbol);
}

TEST(Check, BuildsBlocksBreaksAndBranches) {
  CheckResult r = checked(
      "task t {\n  loop 3 {\n    forward until movedBy(1)\n    break when adjacent(front)\n  }\n"
      "  or {\n    neutral until clear(front)\n    neutral\n  }\n  on near(robot, _) -> goto(0, 0)\n}\n");
  ASSERT_TRUE(r.ok()) << messages(r)[0];
  const Block& body = r.program.tasks[0].body;
  ASSERT_EQ(body.steps.size(), 2u);
  const Block& loop = *body.steps[0].block;
  EXPECT_EQ(loop.kind, Block::Kind::Loop);
  EXPECT_DOUBLE_EQ(loop.count->number, 3);
  ASSERT_EQ(loop.breaks.size(), 1u);
  EXPECT_EQ(loop.breaks[0].predicate, "adjacent");
  EXPECT_EQ(body.steps[1].block->kind, Block::Kind::Or);
  ASSERT_EQ(body.branches.size(), 1u);
  EXPECT_EQ(body.branches[0].when.args[1].kind, Value::Kind::Any);
  EXPECT_EQ(body.branches[0].then->kind, Step::Kind::Command);
  EXPECT_EQ(body.branches[0].then->name, "goto");
}

TEST(Check, ResolvesParametersAndCallArguments) {
  CheckResult r = checked(
      "task square(side = 1.0, turn = 90) {\n  forward until movedBy(side)\n  turn_left until turnedBy(turn)\n}\n"
      "task two {\n  square(side = 2.5, turn = 45)\n}\n");
  ASSERT_TRUE(r.ok()) << messages(r)[0];
  const Task& sq = *r.program.find("square");
  EXPECT_EQ(sq.params.size(), 2u);
  const Value& used = sq.body.steps[0].until->args[0];
  EXPECT_EQ(used.kind, Value::Kind::Param);
  EXPECT_EQ(used.text, "side");
  EXPECT_EQ(used.unit, ArgKind::Distance);
  const Step& call = r.program.find("two")->body.steps[0];
  EXPECT_EQ(call.kind, Step::Kind::Call);
  EXPECT_DOUBLE_EQ(call.args.at("side").number, 2.5);
  EXPECT_NEAR(call.args.at("turn").number, 45 * kDeg, 1e-12);  // converted by the callee's use
}

TEST(Check, DefaultsAreInSIUnitsAndParametersKnowTheirKind) {
  CheckResult r = checked(
      "task square(side = 1.0, turn = 90, spare = 3) {\n  forward until movedBy(side)\n"
      "  turn_left until turnedBy(turn)\n}\n");
  ASSERT_TRUE(r.ok()) << messages(r)[0];
  const Task& sq = *r.program.find("square");
  EXPECT_NEAR(sq.params[1].default_value->number, 90 * kDeg, 1e-12);  // was left in degrees
  EXPECT_EQ(sq.params[1].kind, ArgKind::Angle);
  EXPECT_EQ(sq.params[0].kind, ArgKind::Distance);
  EXPECT_FALSE(sq.params[2].kind);  // never used
}

TEST(Check, KeepsTheRecordingAndProvenance) {
  CheckResult r = checked("task d from \"demos/d.json\" {\n  forward until movedBy(1) @(1.5, -2, 90) seen { clear(front) }\n}\n");
  ASSERT_TRUE(r.ok());
  const Task& d = r.program.tasks[0];
  EXPECT_EQ(d.recording.value_or(""), "demos/d.json");
  const Provenance& p = *d.body.steps[0].provenance;
  EXPECT_TRUE(p.has_pose);
  EXPECT_DOUBLE_EQ(p.x, 1.5);
  EXPECT_DOUBLE_EQ(p.y, -2);
  EXPECT_NEAR(p.yaw, 90 * kDeg, 1e-12);
  ASSERT_EQ(p.seen.size(), 1u);
  EXPECT_EQ(p.seen[0].predicate, "clear");
}

TEST(Check, KeepsTheGuessMarker) {
  CheckResult r = checked("task d {\n  forward until movedBy(1) @(1, 0, 0) guessed seen { clear(front) }\n"
                          "  achieve at(0, 0) guessed\n  forward until movedBy(1)\n}\n");
  ASSERT_TRUE(r.ok()) << messages(r)[0];
  const auto& steps = r.program.tasks[0].body.steps;
  EXPECT_TRUE(steps[0].provenance->guessed);
  EXPECT_TRUE(steps[0].provenance->has_pose);
  EXPECT_TRUE(steps[1].provenance->guessed);
  EXPECT_FALSE(steps[2].provenance.has_value());
}

// A moving motor state without 'until' ends at once (the robot does not move): a
// warning that says so, with a guard to write; a bare 'neutral' (an empty body, a
// default choice) is fine.
TEST(Check, AMovingMotorStateWithoutAGuardIsWarnedAbout) {
  CheckResult r = checked("task d {\n  neutral\n  forward\n  turn_right until turnedBy(90)\n  turn_left\n}\n");
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.diagnostics.size(), 2u);
  EXPECT_EQ(r.diagnostics[0].severity, syntax::Severity::Warning);
  EXPECT_EQ(r.diagnostics[0].message,
            "'forward' has no 'until': it ends at once, and the robot does not move; say when it ends, as in: forward until movedBy(1)");
  EXPECT_EQ(r.diagnostics[1].message,
            "'turn_left' has no 'until': it ends at once, and the robot does not move; say when it ends, as in: turn_left until turnedBy(90)");
}

// A call of no task named like a motor state or a command was meant as that step.
TEST(Check, ACallOfNoTaskThatLooksLikeAStepSaysWhichStep) {
  CheckResult r = checked("task a {\n  forwards\n  turnleft\n  goto_\n}\n");
  ASSERT_EQ(r.diagnostics.size(), 3u);
  EXPECT_EQ(r.diagnostics[0].message, "unknown task 'forwards'; did you mean the motor state 'forward', as in: forward until ...?");
  EXPECT_EQ(r.diagnostics[1].message, "unknown task 'turnleft'; did you mean the motor state 'turn_left', as in: turn_left until ...?");
  EXPECT_EQ(r.diagnostics[2].message, "unknown task 'goto_'; did you mean the command 'goto'?");
}

TEST(Check, AGuessWithoutAGuardIsAnError) {
  CheckResult motor = checked("task d {\n  forward @(1, 0, 0) guessed\n}\n");
  ASSERT_EQ(motor.diagnostics.size(), 2u);  // and the warning that a bare forward ends at once
  EXPECT_EQ(motor.diagnostics[1].message,
            "'guessed' marks a guessed guard, but this step has no guard: add one with 'until', as in: "
            "forward until movedBy(1.0) guessed, or remove 'guessed'");
  EXPECT_EQ(motor.diagnostics[1].begin, 30u);  // at the word itself
  CheckResult command = checked("task d {\n  goto(1, 0) guessed\n}\n");
  ASSERT_EQ(command.diagnostics.size(), 1u);
  EXPECT_EQ(command.diagnostics[0].message, "'guessed' marks a guessed guard, but a command has no guard to guess: remove 'guessed'");
}

// A new file, before its first task is taught, is not wrong: it is warned about, so that
// the studio does not mark a fresh file in red (`spbd run` still refuses it).
TEST(Check, AFileWithoutTasksIsWarnedAboutNotRefused) {
  EXPECT_EQ(messages(checked("")), std::vector<std::string>{"this file has no tasks yet; write one as: task NAME { ... }"});
  EXPECT_TRUE(checked("# only a comment\n").ok());
  EXPECT_EQ(checked("# only a comment\n").diagnostics.at(0).severity, syntax::Severity::Warning);
}

TEST(Check, MeaningIsCheckedOnlyOnceTheTextParses) {
  CheckResult r = checked("task t {\n  unknown_task\n  forward until\n}\n");
  ASSERT_EQ(r.diagnostics.size(), 1u);  // the syntax error; not also the unknown task
  EXPECT_NE(r.diagnostics[0].message.find("expected a condition"), std::string::npos);
}

TEST(Check, WarningsDoNotFailTheCheck) {
  CheckResult r = checked("task t {\n}\n");
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].severity, syntax::Severity::Warning);
  EXPECT_TRUE(r.ok());
}

TEST(Check, AUserCatalogAddsPredicates) {
  std::vector<syntax::Diagnostic> ds;
  Catalog mine = Catalog::standard();
  Catalog extra = Catalog::parse("holding(what: object)\n", ds);
  for (const auto& p : extra.all()) mine.add(p);
  EXPECT_FALSE(check_text("task t { forward until holding(cup) }").ok());
  EXPECT_TRUE(check_text("task t { forward until holding(cup) }", mine).ok());
}

}  // namespace
}  // namespace spbd::program
