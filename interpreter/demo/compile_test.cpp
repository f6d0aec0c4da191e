// Compiling hand-made recordings: the guesses, the provenance, the steps left out.
#include <gtest/gtest.h>

#include <numbers>

#include "spbd/demo/compile.h"
#include "spbd/program/program.h"
#include "spbd/syntax/format.h"
#include "spbd/syntax/parser.h"

namespace spbd::demo {
namespace {

using perception::Arg;

double rad(double degrees) { return degrees * std::numbers::pi / 180; }

ObservedAtom number_atom(const std::string& p, std::vector<double> values, const std::string& text) {
  ObservedAtom o{{p, {}}, text};
  for (double v : values) o.atom.args.push_back(Arg::of(v));
  return o;
}

ObservedAtom word_atom(const std::string& p, std::vector<std::string> words) {
  ObservedAtom o{{p, {}}, p + "("};
  for (size_t i = 0; i < words.size(); ++i) {
    o.atom.args.push_back(Arg::of(words[i]));
    o.text += (i ? ", " : "") + words[i];
  }
  o.text += ")";
  return o;
}

Transition transition(MotorState from, MotorState to, robot::Pose2D pose, std::vector<ObservedAtom> observed) {
  Transition t;
  t.from = from;
  t.to = to;
  t.pose = pose;
  t.observed = std::move(observed);
  return t;
}

// The paper's tracking step (Section VII-B), shown by a drive script: turn left until
// the target is straight ahead, then forward about 20 cm.
Recording tracking_step() {
  Recording r;
  r.header.driven_by = DrivenBy::DriveScript;
  r.transitions = {
      transition(MotorState::Neutral, MotorState::TurnLeft, {0, 0, rad(90)},
                 {number_atom("at", {0, 0}, "at(0, 0)"), number_atom("orientation", {rad(90)}, "orientation(90)"),
                  word_atom("clear", {"front"})}),
      transition(MotorState::TurnLeft, MotorState::Forward, {0, 0, rad(120)},
                 {number_atom("at", {0, 0}, "at(0, 0)"), number_atom("orientation", {rad(120)}, "orientation(120)"),
                  number_atom("turnedBy", {rad(30.4)}, "turnedBy(30.4)"), word_atom("objectSpotted", {"target", "center"})}),
      transition(MotorState::Forward, MotorState::Neutral, {-0.104, 0.1749, rad(120.3)},
                 {number_atom("at", {-0.104, 0.1749}, "at(-0.1, 0.17)"),
                  number_atom("orientation", {rad(120.3)}, "orientation(120.3)"),
                  number_atom("movedBy", {0.212}, "movedBy(0.21)"), word_atom("objectSpotted", {"target", "center"})}),
  };
  return r;
}

TEST(Compile, TheTrackingStepIsGuessedAsThePaperChoseIt) {
  EXPECT_EQ(compile(tracking_step(), "tracking_step", "demos/track.json"),
            "task tracking_step from \"demos/track.json\" {\n"
            "  turn_left until objectSpotted(target, center) @(0.00, 0.00, 120) guessed seen { at(0, 0) orientation(120) "
            "turnedBy(30.4) }\n"
            "  forward until movedBy(0.20) @(-0.10, 0.17, 120) guessed seen { at(-0.1, 0.17) orientation(120.3) "
            "objectSpotted(target, center) }\n"
            "}\n");
}

TEST(Compile, TheStartFromRestIsLeftOutButCanBeRestored) {
  GuessedStep first = guess_step(tracking_step(), 0);
  EXPECT_FALSE(first.kept);
  EXPECT_EQ(first.text, "neutral @(0.00, 0.00, 90) seen { at(0, 0) orientation(90) clear(front) }");
  EXPECT_EQ(first.why, "a start from rest waits for nothing (Section V)");
  EXPECT_TRUE(guess_step(tracking_step(), 2).kept);
}

// A square by drive script, the last run ending against a wall; and a turn during which
// the target stayed straight ahead (it is not what the robot turned for).
TEST(Compile, RunsAndTurnsBecomeMovedByAndTurnedByUnlessSomethingStoppedThem) {
  Recording r;
  r.header.driven_by = DrivenBy::VelocityLog;
  r.transitions = {
      transition(MotorState::Neutral, MotorState::Forward, {0, 0, 0}, {}),
      transition(MotorState::Forward, MotorState::TurnRight, {1.02, 0, 0},
                 {number_atom("movedBy", {1.02}, "movedBy(1.02)"), word_atom("objectSpotted", {"target", "center"})}),
      transition(MotorState::TurnRight, MotorState::Backward, {1.02, 0, rad(-88)},
                 {number_atom("turnedBy", {rad(88.2)}, "turnedBy(88.2)"), word_atom("objectSpotted", {"target", "center"})}),
      transition(MotorState::Backward, MotorState::Neutral, {1.02, 0.33, rad(-88)},
                 {number_atom("movedBy", {0.33}, "movedBy(0.33)"), word_atom("adjacent", {"back"}),
                  word_atom("near", {"robot", "target"})}),
  };
  EXPECT_EQ(compile(r, "square", "sq.json"),
            "task square from \"sq.json\" {\n"
            "  forward until movedBy(1.00) @(1.02, 0.00, 0) guessed seen { objectSpotted(target, center) }\n"
            "  turn_right until turnedBy(90) @(1.02, 0.00, -88) guessed seen { objectSpotted(target, center) }\n"
            "  backward until adjacent(back) @(1.02, 0.33, -88) guessed seen { movedBy(0.33) near(robot, target) }\n"
            "}\n");
}

TEST(Compile, AStopInFrontOfAnObjectIsNearIt) {
  Recording r;
  r.header.driven_by = DrivenBy::DriveScript;
  r.transitions = {transition(MotorState::Neutral, MotorState::Forward, {0, 0, rad(90)}, {}),
                   transition(MotorState::Forward, MotorState::Neutral, {0, 2.71, rad(90)},
                              {number_atom("movedBy", {2.71}, "movedBy(2.71)"), word_atom("objectSpotted", {"crate", "center"}),
                               word_atom("near", {"robot", "crate"}), word_atom("clear", {"left"})})};
  EXPECT_EQ(compile(r, "t01", "r.json"),
            "task t01 from \"r.json\" {\n"
            "  forward until near(robot, crate) @(0.00, 2.71, 90) guessed seen { movedBy(2.71) objectSpotted(crate, center) "
            "clear(left) }\n"
            "}\n");
}

// The tracking step again, but its turn and run commanded live (`turn 30`, `forward
// 0.2`), then a turn held by command for a second: each is what the user asked for or
// what it measured, never the target that happened to come straight ahead.
TEST(Compile, ACommandedMotionIsItsOwnGuardNotWhatWasSeenByChance) {
  Recording r = tracking_step();
  r.header.driven_by = DrivenBy::Commands;
  r.commands = {{0, "turn_by", {rad(30)}, std::nullopt}, {1, "move_by", {0.2}, std::nullopt},
                {2, "turn_left", {1}, std::nullopt}};
  r.transitions[0].command = 0, r.transitions[1].command = 1;
  r.transitions[2].to = MotorState::TurnLeft, r.transitions[2].command = 2;
  r.transitions.push_back(transition(MotorState::TurnLeft, MotorState::Neutral, {-0.104, 0.1749, rad(150)},
                                     {number_atom("turnedBy", {rad(29.7)}, "turnedBy(29.7)"),
                                      word_atom("objectSpotted", {"crate", "center"})}));
  EXPECT_EQ(compile(r, "t", "r.json"),
            "task t from \"r.json\" {\n"
            "  turn_left until turnedBy(30) @(0.00, 0.00, 120) guessed seen { at(0, 0) orientation(120) "
            "objectSpotted(target, center) }\n"
            "  forward until movedBy(0.20) @(-0.10, 0.17, 120) guessed seen { at(-0.1, 0.17) orientation(120.3) "
            "objectSpotted(target, center) }\n"
            "  turn_left until turnedBy(30) @(-0.10, 0.17, 150) guessed seen { objectSpotted(crate, center) }\n"
            "}\n");
  EXPECT_EQ(guess_step(r, 1).why, "the user commanded a turn of 30 degrees: that turn");
  EXPECT_EQ(guess_step(r, 3).why, "the user held turn_left: the turn's angle, rounded to 5 degrees");
}

// Waypoints: each stop at a waypoint is at() of the point pointed at; the turns and runs
// of the goto on the way are left out (they are in the recording).
Recording two_waypoints() {
  Recording r;
  r.header.driven_by = DrivenBy::Waypoints;
  r.header.waypoints = {{0, 1}, {-1, 1}};
  r.transitions = {transition(MotorState::Neutral, MotorState::Forward, {0, 0, rad(90)}, {}),
                   transition(MotorState::Forward, MotorState::Neutral, {0.01, 0.95, rad(90)},
                              {number_atom("at", {0.01, 0.95}, "at(0.01, 0.95)"), number_atom("movedBy", {0.95}, "movedBy(0.95)")}),
                   transition(MotorState::Neutral, MotorState::TurnLeft, {0.01, 0.96, rad(90)}, {}),
                   transition(MotorState::TurnLeft, MotorState::Forward, {0.01, 0.96, rad(150)},
                              {number_atom("turnedBy", {rad(60)}, "turnedBy(60)")}),
                   transition(MotorState::Forward, MotorState::Neutral, {-0.97, 1.02, rad(178)},
                              {number_atom("at", {-0.97, 1.02}, "at(-0.97, 1.02)"), word_atom("clear", {"front"})})};
  r.transitions[1].waypoint = 0;
  r.transitions[4].waypoint = 1;
  return r;
}

TEST(Compile, EachWaypointReachedIsAnAchievedAt) {
  EXPECT_EQ(compile(two_waypoints(), "two", "w.json"),
            "task two from \"w.json\" {\n"
            "  achieve at(0.00, 1.00) @(0.01, 0.95, 90) guessed seen { movedBy(0.95) }\n"
            "  achieve at(-1.00, 1.00) @(-0.97, 1.02, 178) guessed seen { clear(front) }\n"
            "}\n");
  GuessedStep turn = guess_step(two_waypoints(), 3);
  EXPECT_FALSE(turn.kept);
  EXPECT_EQ(turn.text, "turn_left until turnedBy(60) @(0.01, 0.96, 150) guessed");
}

TEST(Compile, ARecordingWithoutMotionIsAnEmptyTask) {
  Recording r;
  EXPECT_EQ(compile(r, "still", "a \"quoted\" name.json"), "task still from \"a \\\"quoted\\\" name.json\" {}\n");
}

TEST(Compile, TaskNames) {
  EXPECT_EQ(task_name_for("demos/demo 3.json"), "demo_3");
  EXPECT_EQ(task_name_for("3.json"), "demo_3");
  EXPECT_EQ(task_name_for("forward.json"), "demo_forward");
  EXPECT_EQ(task_name_for("loop.rec.json"), "demo_loop");
  EXPECT_FALSE(bad_task_name("square"));
  EXPECT_EQ(bad_task_name("turn_left").value_or(""),
            "'turn_left' is a word of the language (a motor state, a command or a keyword), not a task name");
  EXPECT_EQ(bad_task_name("two words").value_or(""),
            "'two words' is not a name a task can have: letters, digits and '_', beginning with a letter, not a keyword");
  EXPECT_TRUE(bad_task_name("task"));
}

TEST(Compile, StepsAreMatchedToTheirTransitionsByPoseAndOrder) {
  Recording r = two_waypoints();
  // Two transitions share a pose (the stop at a waypoint and the turn after it): order decides.
  r.transitions[2].pose = r.transitions[1].pose;
  auto m = match_steps(r, {{0.01, 0.95, 90}, {0.01, 0.95, 90}, {-0.97, 1.02, 178}, {5, 5, 0}});
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[0], std::optional<size_t>(1));
  EXPECT_EQ(m[1], std::optional<size_t>(2));
  EXPECT_EQ(m[2], std::optional<size_t>(4));
  EXPECT_EQ(m[3], std::nullopt);
  // A step moved before another still finds its own.
  auto moved = match_steps(r, {{-0.97, 1.02, 178}, {0.01, 0.95, 90}});
  EXPECT_EQ(moved[0], std::optional<size_t>(4));
  EXPECT_EQ(moved[1], std::optional<size_t>(1));
}

TEST(Compile, ADiscardedTransitionIsRestoredBetweenItsNeighbours) {
  Recording r = two_waypoints();
  program::CheckResult checked = program::check_text(compile(r, "two", "w.json"));
  ASSERT_TRUE(checked.ok());
  auto matches = match_task(r, checked.program.tasks[0]);
  ASSERT_EQ(matches.size(), 2u);
  EXPECT_EQ(matches[0], std::optional<size_t>(1));
  EXPECT_EQ(matches[1], std::optional<size_t>(4));
  EXPECT_EQ(restore_position(matches, 0), 0u);  // the start from rest goes first
  EXPECT_EQ(restore_position(matches, 3), 1u);  // the turn on the way to the second waypoint
  EXPECT_EQ(restore_position(matches, 9), 2u);
}

// The compiled text parses, checks and is already in the canonical layout.
TEST(Compile, TheTextParsesChecksAndIsCanonical) {
  for (const Recording& r : {tracking_step(), two_waypoints()}) {
    std::string text = compile(r, "shown", "rec.json");
    program::CheckResult checked = program::check_text(text);
    std::string messages;
    for (const syntax::Diagnostic& d : checked.diagnostics) messages += d.message + "\n";
    EXPECT_TRUE(checked.ok()) << text << messages;
    syntax::ParseResult parsed = syntax::parse(text);
    std::optional<std::string> formatted = syntax::format(*parsed.tree);
    ASSERT_TRUE(formatted) << text;
    EXPECT_EQ(*formatted, text);
  }
}

// Every transition's step, kept or not, is a step the checker accepts: restoring any of
// them gives a valid task.
TEST(Compile, EveryStepARestoreWouldInsertChecks) {
  for (const Recording& r : {tracking_step(), two_waypoints()}) {
    std::string text = "task all {\n";
    for (size_t i = 0; i < r.transitions.size(); ++i) text += "  " + guess_step(r, i).text + "\n";
    text += "}\n";
    program::CheckResult checked = program::check_text(text);
    std::string messages;
    for (const syntax::Diagnostic& d : checked.diagnostics) messages += d.message + "\n";
    EXPECT_TRUE(checked.ok()) << text << messages;
  }
}

}  // namespace
}  // namespace spbd::demo
