// Every example of docs/semantics.md, run on the fake robot (with its room as the map of
// goto): the trace that follows
// each example in the document must be the one playback gives. With
// SPBD_UPDATE_GOLDENS=1 the document's traces are rewritten instead.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "runtime/fake_robot.h"
#include "spbd/runtime/playback.h"
#include "spbd/world/occupancy_grid.h"

namespace spbd::runtime {
namespace {

namespace fs = std::filesystem;

fs::path document() { return fs::path(__FILE__).parent_path() / ".." / ".." / "docs" / "semantics.md"; }

struct Example {
  std::string heading, task;
  size_t trace_begin = 0, trace_end = 0;  // of the trace block's contents in the document
  std::string trace;
};

// The ```task blocks and the ```trace block after each.
std::vector<Example> examples(const std::string& doc) {
  std::vector<Example> out;
  std::string heading;
  for (size_t at = 0; at < doc.size();) {
    size_t end = doc.find('\n', at);
    if (end == std::string::npos) end = doc.size();
    std::string_view line(doc.data() + at, end - at);
    if (line.starts_with("## ")) heading = std::string(line.substr(3));
    if (line == "```task") {
      size_t close = doc.find("\n```\n", end);
      Example e{heading, doc.substr(end + 1, close - end), 0, 0, {}};
      size_t open = doc.find("```trace\n", close);
      e.trace_begin = open + 9;
      e.trace_end = doc.find("```\n", e.trace_begin);
      e.trace = doc.substr(e.trace_begin, e.trace_end - e.trace_begin);
      out.push_back(e);
      end = e.trace_end + 3;
    }
    at = end + 1;
  }
  return out;
}

// The fake robot's room as a map for goto: 12 m square about the origin, the wall at x = 3.
const world::OccupancyGrid& room_map() {
  static const world::OccupancyGrid map = [] {
    world::OccupancyGrid g(240, 240, 0.05, -6, -6);
    for (int cy = 0; cy < g.height(); ++cy) g.set_occupied(g.cell_x(testing::FakeRobot::kWall + 0.025), cy, true);
    return g;
  }();
  return map;
}

std::string run(const std::string& text, bool native = true) {
  program::CheckResult checked = program::check_text(text);
  if (!checked.ok()) return "does not check: " + checked.diagnostics[0].message + "\n";
  perception::Options models;
  models.native = native;
  auto created = perception::Perception::create(models);
  testing::FakeRobot robot;
  PlaybackOptions options;
  options.max_time = 60;
  options.file_name = "example";
  options.map = &room_map();
  std::string trace;
  Playback playback(checked.program, *created.perception, robot, options);
  playback.on_event([&](const TraceEvent& e) { trace += to_text(e) + "\n"; });
  playback.begin(checked.program.tasks.back().name);
  playback.run();
  if (robot.velocity().linear != 0 || robot.velocity().angular != 0) trace += "THE ROBOT WAS LEFT MOVING\n";
  return trace;
}

TEST(Semantics, EveryExampleOfTheDocumentGivesItsTrace) {
  std::ifstream in(document());
  ASSERT_TRUE(in) << document();
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string doc = buffer.str();
  std::vector<Example> found = examples(doc);
  ASSERT_GE(found.size(), 12u);
  bool update = std::getenv("SPBD_UPDATE_GOLDENS") != nullptr;
  for (auto it = found.rbegin(); it != found.rend(); ++it) {  // from the end, so offsets hold
    std::string trace = run(it->task);
    if (update) doc.replace(it->trace_begin, it->trace_end - it->trace_begin, trace);
    else EXPECT_EQ(trace, it->trace) << "in the example \"" << it->heading << "\"";
  }
  if (update) std::ofstream(document()) << doc;
}

// The Lua models are the specification of the native twins: through them alone, every
// example plays back the same, tick for tick. A step that begins in the same tick as
// the one before it ended measures its movedBy/turnedBy from its own start in Lua too.
TEST(Semantics, EveryExampleGivesTheSameTraceThroughTheLuaModels) {
  std::ifstream in(document());
  ASSERT_TRUE(in) << document();
  std::stringstream buffer;
  buffer << in.rdbuf();
  for (const Example& e : examples(buffer.str()))
    EXPECT_EQ(run(e.task, false), run(e.task, true)) << "in the example \"" << e.heading << "\"";
  const char* back_to_back =
      "task a {\n  forward until movedBy(0.5)\n  forward until movedBy(0.5)\n"
      "  turn_left until turnedBy(45)\n  turn_left until turnedBy(45)\n}\n";
  EXPECT_EQ(run(back_to_back, false), run(back_to_back, true));
}

// Motor states drive at the robot's own speeds (a worldfile's motor_speeds), unless the
// playback is given others; else at the defaults.
TEST(Semantics, MotorStatesDriveAtTheRobotsOwnSpeedsUnlessGivenOthers) {
  program::CheckResult checked = program::check_text("task a { forward until movedBy(50) }\ntask b { turn_right until turnedBy(500) }");
  ASSERT_TRUE(checked.ok());
  auto created = perception::Perception::create();
  auto first_velocity = [&](testing::FakeRobot& robot, PlaybackOptions options, const char* task) {
    Playback playback(checked.program, *created.perception, robot, options);
    playback.begin(task);
    playback.tick();
    return robot.velocity();
  };
  testing::FakeRobot plain;
  EXPECT_EQ(first_velocity(plain, {}, "a").linear, 0.3);
  testing::FakeRobot own;
  own.set_motor_speeds({0.45, 0.1, 0.8});
  EXPECT_EQ(first_velocity(own, {}, "a").linear, 0.45);
  EXPECT_EQ(first_velocity(own, {}, "b").angular, -0.8);
  PlaybackOptions given;
  given.motors = robot::MotorSpeeds{0.2, 0.1, 0.25};
  EXPECT_EQ(first_velocity(own, given, "a").linear, 0.2);
}

TEST(Semantics, TheRobotIsStoppedHoweverPlaybackEnds) {
  for (const char* text : {"task a { forward until movedBy(0.5) }", "task a { forward until movedBy(50) }",
                           "task a { forward until movedBy(1)\n break when movedBy(0.5) }"}) {
    program::CheckResult checked = program::check_text(text);
    ASSERT_TRUE(checked.ok());
    auto created = perception::Perception::create();
    testing::FakeRobot robot;
    PlaybackOptions options;
    options.max_time = 2;
    Playback playback(checked.program, *created.perception, robot, options);
    playback.begin("a");
    Result r = playback.run();
    EXPECT_NE(r.outcome, Outcome::Running);
    EXPECT_EQ(robot.velocity().linear, 0) << text;
    EXPECT_EQ(robot.velocity().angular, 0) << text;
  }
}

TEST(Semantics, StoppingByTheUserStopsTheRobot) {
  program::CheckResult checked = program::check_text("task a { forward until movedBy(50) }");
  auto created = perception::Perception::create();
  testing::FakeRobot robot;
  {
    Playback playback(checked.program, *created.perception, robot);
    playback.begin("a");
    for (int i = 0; i < 5; ++i) playback.tick();
    EXPECT_GT(robot.velocity().linear, 0);
    playback.stop();
    EXPECT_EQ(playback.outcome(), Outcome::Stopped);
    EXPECT_EQ(robot.velocity().linear, 0);
  }
  {
    auto p = std::make_unique<Playback>(checked.program, *created.perception, robot);
    p->begin("a");
    p->tick();
    EXPECT_GT(robot.velocity().linear, 0);
    p.reset();  // destroyed while running
    EXPECT_EQ(robot.velocity().linear, 0);
  }
}

TEST(Semantics, AModelErrorEndsPlaybackWithWhereItWas) {
  program::CheckResult checked = program::check_text("task a {\n  forward until objectSpotted(ghost, center)\n}\n");
  ASSERT_TRUE(checked.ok());
  auto created = perception::Perception::create();
  testing::FakeRobot robot;
  PlaybackOptions options;
  options.file_name = "a.task";
  std::vector<TraceEvent> events;
  Playback playback(checked.program, *created.perception, robot, options);
  playback.on_event([&](const TraceEvent& e) { events.push_back(e); });
  playback.begin("a");
  Result r = playback.run();
  EXPECT_EQ(r.outcome, Outcome::Error);
  EXPECT_NE(r.reason.find("no object named 'ghost'"), std::string::npos) << r.reason;
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().where, "a.task:2:17");
  EXPECT_EQ(robot.velocity().linear, 0);
}

}  // namespace
}  // namespace spbd::runtime

namespace spbd::runtime {
namespace {

// A robot whose sensor data stops coming: its frames keep the time of the first.
class FrozenRobot : public testing::FakeRobot {
 public:
  robot::SensorFrame sense() override {
    robot::SensorFrame f = FakeRobot::sense();
    if (!first_) first_ = f.time;
    f.time = *first_;
    return f;
  }

 private:
  std::optional<double> first_;
};

TEST(Semantics, SensorDataOlderThanTheTimeoutStopsTheRobot) {
  program::CheckResult checked = program::check_text("task a { forward until movedBy(50) }");
  auto created = perception::Perception::create();
  FrozenRobot robot;
  PlaybackOptions options;
  options.sensor_timeout = 0.5;
  Playback playback(checked.program, *created.perception, robot, options);
  playback.begin("a");
  Result r = playback.run();
  EXPECT_EQ(r.outcome, Outcome::Error);
  EXPECT_NE(r.reason.find("no new sensor data"), std::string::npos) << r.reason;
  EXPECT_EQ(robot.velocity().linear, 0);
  EXPECT_LT(robot.pose().x, 0.3);  // it stopped within the timeout (0.5 s at 0.3 m/s)
}

// A robot whose backend says its data cannot be trusted after a second (a ROS robot
// whose odometry went quiet): playback ends with the backend's words, the robot stopped.
class FaultyRobot : public testing::FakeRobot {
 public:
  robot::SensorFrame sense() override {
    robot::SensorFrame f = FakeRobot::sense();
    if (f.time >= 1.0) f.fault = "sensor data stale: no odom for 0.5 s";
    return f;
  }
};

TEST(Semantics, ABackendsFaultEndsPlaybackWithItsWordsAndStopsTheRobot) {
  program::CheckResult checked = program::check_text("task a { forward until movedBy(50) }");
  auto created = perception::Perception::create();
  FaultyRobot robot;
  Playback playback(checked.program, *created.perception, robot);
  playback.begin("a");
  Result r = playback.run();
  EXPECT_EQ(r.outcome, Outcome::Error);
  EXPECT_EQ(r.reason, "sensor data stale: no odom for 0.5 s");
  EXPECT_EQ(robot.velocity().linear, 0);
  EXPECT_NEAR(r.time, 1.0, 1e-6);
}

}  // namespace
}  // namespace spbd::runtime
