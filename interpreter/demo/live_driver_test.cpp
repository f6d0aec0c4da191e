// The live driver on the fake robot of the runtime's tests (exact kinematics, an empty
// room, a wall at x = 3): commands given while the recording runs, as the REPL and the studio give them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "demo/testing.h"
#include "runtime/fake_robot.h"
#include "spbd/demo/compile.h"
#include "spbd/demo/recorder.h"

namespace spbd::demo {
namespace {

using runtime::testing::FakeRobot;
using testing::models;
using testing::states;

// A recorder with a live driver in an empty 8 m room, begun; `lines` gets what it writes.
struct Live {
  FakeRobot robot;
  world::OccupancyGrid room{160, 160, 0.05, -4, -4};
  LiveDriver driver{control::Planner(room, control::Footprint::of(robot.description())), robot.description().limits};
  perception::Context context = [this] {
    perception::Context c;
    c.robot = &robot.description();
    return c;
  }();
  Recorder recorder{robot, models(), context};
  std::vector<std::string> lines;

  Live() {
    recorder.on_line([this](const std::string& line) { lines.push_back(line); });
    recorder.begin(driver, {});
  }
  // Ticks until the driver has carried out all it was given; the ticks taken.
  int until_idle(int limit = 2000) {
    int n = 0;
    do recorder.tick(), ++n;
    while (!driver.idle() && n < limit);
    return n;
  }
};

TEST(LiveDriver, StandsStillUntilGivenACommandAndNeverEndsTheRecordingItself) {
  Live live;
  for (int i = 0; i < 50; ++i) EXPECT_TRUE(live.recorder.tick());
  EXPECT_TRUE(live.driver.idle());
  EXPECT_TRUE(live.recorder.recording().transitions.empty());
  EXPECT_EQ(live.robot.velocity().linear, 0);
  EXPECT_EQ(live.recorder.recording().header.driven_by, DrivenBy::Commands);
}

TEST(LiveDriver, CommandsAreCarriedOutInTurnEachEndingInAStop) {
  Live live;
  ASSERT_FALSE(live.driver.give("move_by", {0.5}));
  ASSERT_FALSE(live.driver.give("turn_by", {std::numbers::pi / 2}));
  ASSERT_FALSE(live.driver.give("forward", {1.0}));
  live.until_idle();
  const Recording& r = live.recorder.finish();
  EXPECT_EQ(states(r), "neutral->forward forward->neutral neutral->turn_left turn_left->neutral neutral->forward "
                       "forward->neutral ");
  // Each transition names the command under way when its new state began.
  std::vector<std::optional<size_t>> commands;
  for (const Transition& t : r.transitions) commands.push_back(t.command);
  EXPECT_EQ(commands, (std::vector<std::optional<size_t>>{0, 0, 1, 1, 2, 2}));
  ASSERT_EQ(r.commands.size(), 3u);
  EXPECT_EQ(r.commands[1].name, "turn_by");
  EXPECT_NEAR(r.transitions[1].pose.x, 0.5, 0.02);
  EXPECT_NEAR(r.transitions[3].pose.yaw, std::numbers::pi / 2, 0.035);
  // The drive compiles as a drive script would: a run, a turn, a run.
  std::string text = compile(r, "hop", "hop.json");
  EXPECT_NE(text.find("  forward until movedBy(0.50) @("), std::string::npos) << text;
  EXPECT_NE(text.find("  turn_left until turnedBy(90) @("), std::string::npos) << text;
  EXPECT_NE(text.find("  forward until movedBy(0.30) @("), std::string::npos) << text;  // 1 s at 0.3 m/s
}

TEST(LiveDriver, AGotoIsAWaypointPointedAtAndCompilesToAchieveAt) {
  Live live;
  ASSERT_FALSE(live.driver.give("goto", {1, 0}));
  ASSERT_FALSE(live.driver.give("goto", {1, 1}));
  std::vector<WaypointAhead> ahead = live.driver.waypoints_ahead();
  ASSERT_EQ(ahead.size(), 2u);
  EXPECT_EQ(ahead[0].index, 0u);
  EXPECT_EQ(ahead[0].point.x, 1);
  EXPECT_EQ(ahead[0].point.y, 0);
  EXPECT_EQ(ahead[1].index, 1u);
  EXPECT_EQ(ahead[1].point.y, 1);
  live.until_idle();
  EXPECT_TRUE(live.driver.waypoints_ahead().empty());
  const Recording& r = live.recorder.finish();
  ASSERT_EQ(r.header.waypoints.size(), 2u);
  std::vector<size_t> marked;
  for (const Transition& t : r.transitions)
    if (t.waypoint) marked.push_back(*t.waypoint);
  EXPECT_EQ(marked, (std::vector<size_t>{0, 1}));
  std::string text = compile(r, "two", "w.json");
  EXPECT_NE(text.find("  achieve at(1.00, 0.00) @("), std::string::npos) << text;
  EXPECT_NE(text.find("  achieve at(1.00, 1.00) @("), std::string::npos) << text;
  EXPECT_EQ(text.find("until"), std::string::npos) << "the turns on the way are goto's own: " << text;
}

TEST(LiveDriver, AWaypointMovedOnTheWayIsWhereTheRobotGoesAndWhatItRecords) {
  Live live;
  ASSERT_FALSE(live.driver.give("goto", {2, 0}));
  for (int i = 0; i < 20; ++i) live.recorder.tick();  // under way
  ASSERT_FALSE(live.driver.repoint(0, {1, 1}));
  live.until_idle();
  robot::Pose2D p = live.robot.pose();
  EXPECT_LT(std::hypot(p.x - 1, p.y - 1), 0.1);
  const Recording& r = live.recorder.finish();
  ASSERT_EQ(r.commands.size(), 2u);
  EXPECT_EQ(r.commands[1].waypoint, std::optional<size_t>(0));
  EXPECT_EQ(r.header.waypoints.at(0).x, 1);
  EXPECT_NE(compile(r, "moved", "m.json").find("achieve at(1.00, 1.00)"), std::string::npos);
  EXPECT_EQ(*live.driver.repoint(0, {0, 0}), "waypoint 0 was reached already");
  EXPECT_EQ(*live.driver.repoint(5, {0, 0}), "there is no waypoint 5");
}

// The page drags a drawn waypoint by the number it is given: the gotos' own count (other
// commands between them take no number), still right once the first has been reached.
TEST(LiveDriver, TheWaypointsAheadKeepTheNumbersRepointKnowsThemBy) {
  Live live;
  ASSERT_FALSE(live.driver.give("goto", {1, 0}));
  ASSERT_FALSE(live.driver.give("turn_by", {std::numbers::pi / 2}));
  ASSERT_FALSE(live.driver.give("goto", {1, 1.5}));
  int ticks = 0;
  while (live.driver.waypoints_ahead().size() == 2 && ++ticks < 500) live.recorder.tick();
  std::vector<WaypointAhead> ahead = live.driver.waypoints_ahead();
  ASSERT_EQ(ahead.size(), 1u);
  EXPECT_EQ(ahead[0].index, 1u);
  EXPECT_EQ(ahead[0].point.y, 1.5);
  ASSERT_FALSE(live.driver.repoint(ahead[0].index, {0.5, 1}));
  ahead = live.driver.waypoints_ahead();
  ASSERT_EQ(ahead.size(), 1u);
  EXPECT_EQ(ahead[0].index, 1u);
  EXPECT_EQ(ahead[0].point.x, 0.5);
  EXPECT_EQ(ahead[0].point.y, 1);
  live.until_idle();
  robot::Pose2D p = live.robot.pose();
  EXPECT_LT(std::hypot(p.x - 0.5, p.y - 1), 0.1);
}

// The page bends the path: a new waypoint put in before one ahead, the one the robot is
// on its way to or one queued. It takes the next number, as a tap's would.
TEST(LiveDriver, AWaypointInsertedIntoThePathIsVisitedInItsPlace) {
  Live live;
  ASSERT_FALSE(live.driver.give("goto", {2, 0}));
  ASSERT_FALSE(live.driver.give("goto", {2, 2}));
  for (int i = 0; i < 20; ++i) live.recorder.tick();  // on its way to (2, 0)
  ASSERT_FALSE(live.driver.insert(0, {1, 1}));
  ASSERT_FALSE(live.driver.insert(1, {1.5, 1}));
  std::vector<size_t> order;
  for (const WaypointAhead& w : live.driver.waypoints_ahead()) order.push_back(w.index);
  EXPECT_EQ(order, (std::vector<size_t>{2, 0, 3, 1}));
  EXPECT_EQ(*live.driver.insert(7, {0, 0}), "there is no waypoint 7");
  EXPECT_EQ(*live.driver.insert(0, {NAN, 0}), "a waypoint needs finite numbers");
  live.until_idle(4000);
  robot::Pose2D p = live.robot.pose();
  EXPECT_LT(std::hypot(p.x - 2, p.y - 2), 0.1);
  EXPECT_EQ(*live.driver.insert(1, {0, 0}), "waypoint 1 was reached already");
  const Recording& r = live.recorder.finish();
  std::vector<size_t> reached;
  for (const Transition& t : r.transitions)
    if (t.waypoint) reached.push_back(*t.waypoint);
  EXPECT_EQ(reached, (std::vector<size_t>{2, 0, 3, 1}));
  std::string text = compile(r, "bent", "b.json");
  size_t first = text.find("achieve at(1.00, 1.00)"), second = text.find("achieve at(2.00, 0.00)"),
         third = text.find("achieve at(1.50, 1.00)"), last = text.find("achieve at(2.00, 2.00)");
  ASSERT_NE(last, std::string::npos) << text;
  EXPECT_TRUE(first < second && second < third && third < last) << text;
  std::string written;
  for (const std::string& line : live.lines) written += line + "\n";
  ReadRecording read = read_recording(written);
  ASSERT_TRUE(read.recording) << (read.diagnostics.empty() ? "" : read.diagnostics[0].message);
  EXPECT_EQ(compile(*read.recording, "bent", "b.json"), text);
}

TEST(LiveDriver, CancellingDropsWhatWasQueuedAndStopsTheRobot) {
  Live live;
  ASSERT_FALSE(live.driver.give("forward", {5}));
  ASSERT_FALSE(live.driver.give("turn_left", {5}));
  for (int i = 0; i < 10; ++i) live.recorder.tick();
  live.driver.cancel();
  EXPECT_TRUE(live.driver.idle());
  for (int i = 0; i < 10; ++i) live.recorder.tick();
  EXPECT_EQ(live.robot.velocity().linear, 0);
  EXPECT_EQ(live.robot.velocity().angular, 0);
  const Recording& r = live.recorder.finish();
  EXPECT_EQ(r.commands.back().name, "stop");
  EXPECT_EQ(states(r), "neutral->forward forward->neutral ");
}

// A drive button held: each "held" while the state is under way extends it (one command,
// one run, however many times it is said); let go, the robot stops at once; fallen silent,
// it stops by itself when the last hold runs out.
TEST(LiveDriver, AHeldButtonKeepsItsMotorStateGoingAndLettingGoEndsIt) {
  Live live;
  ASSERT_FALSE(live.driver.hold("forward", 0.5));
  for (int i = 0; i < 30; ++i) {  // 3 s, "held" every 0.3 s
    if (i % 3 == 0) {
      ASSERT_FALSE(live.driver.hold("forward", 0.5));
    }
    live.recorder.tick();
  }
  EXPECT_GT(live.robot.velocity().linear, 0);
  live.driver.release();
  live.recorder.tick();
  EXPECT_EQ(live.robot.velocity().linear, 0);
  double x = live.robot.pose().x;
  live.until_idle();
  EXPECT_NEAR(live.robot.pose().x, x, 1e-9) << "let go: no further";

  ASSERT_FALSE(live.driver.hold("turn_left", 0.5));  // held once, then silent
  int ticks = live.until_idle();
  EXPECT_LE(ticks, 5 + 1 + 5 + 1) << "0.5 s turning, 0.5 s standing still";
  const Recording& r = live.recorder.finish();
  EXPECT_EQ(states(r), "neutral->forward forward->neutral neutral->turn_left turn_left->neutral ");
  ASSERT_EQ(r.commands.size(), 2u);
  EXPECT_EQ(r.commands[0].name, "forward");
  std::string text = compile(r, "push", "push.json");
  EXPECT_NE(text.find("  forward until movedBy("), std::string::npos) << text;
  EXPECT_NE(live.driver.hold("sideways", 1), std::nullopt);
  EXPECT_NE(live.driver.hold("forward", 0), std::nullopt);
}

TEST(LiveDriver, AGotoThatFindsNoWayFailsOnceAndTheRecordingGoesOn) {
  Live live;
  ASSERT_FALSE(live.driver.give("goto", {30, 0}));  // outside the room
  live.until_idle();
  std::optional<std::string> failed = live.driver.take_failure();
  ASSERT_TRUE(failed);
  EXPECT_EQ(*failed, "goto(30, 0) failed: the goal (30.00, 0.00) is outside the map");
  EXPECT_FALSE(live.driver.take_failure());
  EXPECT_TRUE(live.recorder.tick());
}

TEST(LiveDriver, WhatIsNotACommandIsRefusedWithTheReason) {
  Live live;
  EXPECT_EQ(*live.driver.give("fly", {1}),
            "'fly' is not a command to drive by (goto, move_by, turn_by, turn_to, or a motor state)");
  EXPECT_EQ(*live.driver.give("goto", {1}), "goto takes x and y");
  EXPECT_EQ(*live.driver.give("move_by", {NAN}), "move_by needs finite numbers");
  EXPECT_EQ(*live.driver.give("forward", {0}), "forward takes the seconds to hold it, more than 0");
  EXPECT_TRUE(live.driver.idle());
  EXPECT_TRUE(live.recorder.recording().commands.empty());
}

TEST(LiveDriver, ItsRecordingReadsBackTheSame) {
  Live live;
  ASSERT_FALSE(live.driver.give("goto", {1, 0}));
  ASSERT_FALSE(live.driver.give("turn_to", {std::numbers::pi}));
  ASSERT_FALSE(live.driver.give("backward", {1}));
  live.until_idle();
  const Recording& r = live.recorder.finish();
  std::string written;
  for (const std::string& line : live.lines) written += line + "\n";
  ReadRecording read = read_recording(written);
  ASSERT_TRUE(read.recording) << (read.diagnostics.empty() ? "" : read.diagnostics[0].message);
  EXPECT_TRUE(read.diagnostics.empty());
  EXPECT_EQ(recording_text(*read.recording), recording_text(r));
  EXPECT_EQ(compile(*read.recording, "t", "t.json"), compile(r, "t", "t.json"));
  EXPECT_EQ(read.recording->header.waypoints.size(), 1u);
  EXPECT_NE(live.lines.front().find("\"version\":2"), std::string::npos);
}

}  // namespace
}  // namespace spbd::demo
