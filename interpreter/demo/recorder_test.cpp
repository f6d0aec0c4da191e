// The recorder on the fake robot of the runtime's tests (exact kinematics, a wall at
// x = 3, a target with fiducial 3 at (2, 2)): drive scripts, velocity logs, waypoints.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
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

perception::Context context_for(const FakeRobot& robot) {
  perception::Context c;
  c.robot = &robot.description();
  c.objects = {{"target", 3, robot::Point2D{2, 2}}};
  return c;
}

DriveScript script(const std::string& text) {
  std::vector<syntax::Diagnostic> ds;
  auto s = parse_drive_script(text, ds);
  EXPECT_TRUE(s && ds.empty());
  return s.value_or(DriveScript{});
}

double measured(const Transition& t, const std::string& predicate) {
  for (const ObservedAtom& o : t.observed)
    if (o.atom.predicate == predicate) return o.atom.args.at(0).number;
  ADD_FAILURE() << "no " << predicate << " observed";
  return NAN;
}

TEST(Recorder, ADriveScriptIsRecordedTransitionByTransition) {
  FakeRobot robot;
  Recorder recorder(robot, models(), context_for(robot));
  std::vector<std::string> lines;
  recorder.on_line([&](const std::string& line) { lines.push_back(line); });
  auto driver = drive_by_script(script("forward 2  # 0.6 m\nturn_left 2\n"));
  const Recording& r = recorder.record(*driver, {});
  EXPECT_EQ(states(r), "neutral->forward forward->turn_left turn_left->neutral ");
  ASSERT_EQ(r.transitions.size(), 3u);
  EXPECT_NEAR(r.transitions[1].time, 2.0, 1e-9);
  EXPECT_NEAR(r.transitions[1].pose.x, 0.6, 1e-9);
  EXPECT_NEAR(measured(r.transitions[1], "movedBy"), 0.6, 1e-9);
  EXPECT_NEAR(measured(r.transitions[2], "turnedBy"), 1.0, 1e-9);
  EXPECT_EQ(r.header.driven_by, DrivenBy::DriveScript);
  EXPECT_EQ(r.end->reason, "the drive script ended");
  EXPECT_EQ(recorder.ending(), Recorder::Ending::Done);
  // The lines went out as they happened: the header first, the end last, a path sample each 0.5 s.
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front(), header_line(r.header));
  EXPECT_EQ(lines.back(), end_line(*r.end));
  EXPECT_EQ(r.path.size(), 8u);  // 0, 0.5, ... 3.5 (it ended at 4.0)
  EXPECT_EQ(robot.velocity().linear, 0);
  EXPECT_EQ(robot.velocity().angular, 0);
}

TEST(Recorder, ANoisyVelocityLogGivesOnlyTheRealTransitions) {
  std::string text = "# t linear angular\n";
  for (int i = 0; i < 30; ++i)  // forward with a wobble, a 0.1 s hiccup at 1.5 s
    text += std::to_string(0.1 * i) + " " + (i == 15 ? "0.0" : "0.3") + " " + (i % 2 ? "0.2" : "-0.2") + "\n";
  text += "3.0 0 0.01\n3.5 0 0\n";
  std::vector<syntax::Diagnostic> ds;
  auto log = parse_velocity_log(text, ds);
  ASSERT_TRUE(log);
  FakeRobot robot;
  Recorder recorder(robot, models(), context_for(robot));
  auto driver = drive_by_log(std::move(*log));
  const Recording& r = recorder.record(*driver, {});
  EXPECT_EQ(states(r), "neutral->forward forward->neutral ");
  EXPECT_NEAR(r.transitions[1].time, 3.0, 1e-9);
}

TEST(Recorder, TheTimeLimitEndsItAndStopsTheRobot) {
  FakeRobot robot;
  RecorderOptions options;
  options.max_time = 1.0;
  Recorder recorder(robot, models(), context_for(robot), options);
  auto driver = drive_by_script(script("forward 10\n"));
  const Recording& r = recorder.record(*driver, {});
  EXPECT_EQ(recorder.ending(), Recorder::Ending::TimedOut);
  EXPECT_EQ(states(r), "neutral->forward forward->neutral ");
  EXPECT_EQ(r.end->reason, "the recording reached its time limit (1 s)");
  EXPECT_GE(robot.stops(), 1);
  EXPECT_EQ(robot.velocity().linear, 0);
}

// A robot whose backend says its data went stale after a second (a ROS robot's odometry
// gone quiet): the recording ends there, failed, with the backend's words, the robot stopped.
class FaultyRobot : public FakeRobot {
 public:
  robot::SensorFrame sense() override {
    robot::SensorFrame f = FakeRobot::sense();
    if (f.time >= 1.0) f.fault = "sensor data stale: no /odom for 0.5 s";
    return f;
  }
};

TEST(Recorder, StaleSensorDataEndItFailedAndStopTheRobot) {
  FaultyRobot robot;
  Recorder recorder(robot, models(), context_for(robot), {});
  auto driver = drive_by_script(script("forward 10\n"));
  const Recording& r = recorder.record(*driver, {});
  EXPECT_EQ(recorder.ending(), Recorder::Ending::Failed);
  EXPECT_EQ(r.end->reason, "sensor data stale: no /odom for 0.5 s");
  EXPECT_NEAR(r.end->time, 1.0, 0.11);  // within a tick of it
  EXPECT_EQ(robot.velocity().linear, 0);
}

TEST(Recorder, FinishingEarlyStopsTheRobotAndEndsTheState) {
  FakeRobot robot;
  Recorder recorder(robot, models(), context_for(robot));
  auto driver = drive_by_script(script("forward 10\n"));
  recorder.begin(*driver, {});
  for (int i = 0; i < 10; ++i) recorder.tick();
  const Recording& r = recorder.finish();
  EXPECT_EQ(recorder.ending(), Recorder::Ending::Stopped);
  EXPECT_EQ(states(r), "neutral->forward forward->neutral ");
  EXPECT_EQ(r.end->reason, "stopped by the user");
  EXPECT_EQ(robot.velocity().linear, 0);
}

// The crash case: mid-way, the partial file already holds what happened up to the
// last half second, and reads as a recording cut short.
TEST(Recorder, MidWayThePartialFileHoldsTheRecordingSoFar) {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("spbd_recorder_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  FakeRobot robot;
  RecordingWriter writer((dir / "rec.json").string());
  Recorder recorder(robot, models(), context_for(robot));
  recorder.on_line([&](const std::string& line) { writer.add(line); });
  auto driver = drive_by_script(script("forward 1\nturn_left 5\n"));
  recorder.begin(*driver, {});
  for (int i = 0; i < 20; ++i) recorder.tick();  // 2 s: forward, then turning
  std::ifstream in(writer.partial_path(), std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ReadRecording rr = read_recording(text);
  ASSERT_TRUE(rr.recording);
  EXPECT_EQ(states(*rr.recording), "neutral->forward forward->turn_left ");
  EXPECT_EQ(rr.recording->path.size(), 4u);  // 0, 0.5, 1.0, 1.5
  ASSERT_EQ(rr.diagnostics.size(), 1u);
  EXPECT_EQ(rr.diagnostics[0].message, "the recording was cut short: it has no end record; read up to line 7");
  std::filesystem::remove_all(dir);
}

// The paper's tracking step shown on the fake robot, compiled: the guesses are the
// predicates the paper's user chose (Section VII-B).
TEST(Recorder, TheTrackingStepCompilesToThePapersChoice) {
  FakeRobot robot;
  Recorder recorder(robot, models(), context_for(robot));
  auto driver = drive_by_script(script("turn_left 1.6\nforward 0.7\n"));
  const Recording& r = recorder.record(*driver, {});
  std::string text = compile(r, "tracking_step", "track.json");
  EXPECT_NE(text.find("  turn_left until objectSpotted(target, center) @(0.00, 0.00, 46) guessed"), std::string::npos)
      << text;
  EXPECT_NE(text.find("  forward until movedBy(0.20) @(0.15, 0.15, 46) guessed"), std::string::npos) << text;
}

TEST(Recorder, WaypointsAreReachedByGotoAndMarked) {
  FakeRobot robot;
  world::OccupancyGrid room(160, 160, 0.05, -4, -4);
  control::Planner planner(room, control::Footprint::of(robot.description()));
  Recorder recorder(robot, models(), context_for(robot));
  auto driver = drive_to_waypoints({{1, 0}, {1, 1}}, planner, robot.description().limits);
  const Recording& r = recorder.record(*driver, {});
  EXPECT_EQ(recorder.ending(), Recorder::Ending::Done);
  std::vector<size_t> marked;
  for (const Transition& t : r.transitions)
    if (t.waypoint) {
      marked.push_back(*t.waypoint);
      EXPECT_EQ(t.to, MotorState::Neutral);
      robot::Point2D w = r.header.waypoints[*t.waypoint];
      EXPECT_LT(std::hypot(t.pose.x - w.x, t.pose.y - w.y), 0.1);
    }
  EXPECT_EQ(marked, (std::vector<size_t>{0, 1}));
  std::string text = compile(r, "two", "w.json");
  EXPECT_NE(text.find("  achieve at(1.00, 0.00) @("), std::string::npos) << text;
  EXPECT_NE(text.find("  achieve at(1.00, 1.00) @("), std::string::npos) << text;
}

TEST(DriveScript, MistakesAreNamedWhereTheyAre) {
  std::string text = "forward 2\nforwad 1\nturn_left\nbackward -1\nneutral 1 2\n";
  std::vector<syntax::Diagnostic> ds;
  EXPECT_FALSE(parse_drive_script(text, ds));
  EXPECT_EQ(syntax::render_all(ds, syntax::SourceText("drive.txt", text)),
            "drive.txt:2:1: error: 'forwad' is not a motor state; did you mean 'forward'?\n"
            "  forwad 1\n"
            "  ^~~~~~\n"
            "drive.txt:3:1: error: 'turn_left' needs the seconds to hold it: turn_left 2.5\n"
            "  turn_left\n"
            "  ^~~~~~~~~\n"
            "drive.txt:4:10: error: the seconds must be a positive number, not '-1'\n"
            "  backward -1\n"
            "           ^~\n"
            "drive.txt:5:11: error: a line holds one motor state and its seconds; '2' is extra\n"
            "  neutral 1 2\n"
            "            ^\n");
  ds.clear();
  EXPECT_FALSE(parse_drive_script("# nothing\n\n", ds));
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].message, "the drive script holds no motor states (lines like: forward 2.5)");
}

TEST(VelocityLog, MistakesAreNamedWhereTheyAre) {
  std::string text = "0 0.3 0\n0.5 0.3\n0 0 0\n1 fast 0\n";
  std::vector<syntax::Diagnostic> ds;
  EXPECT_FALSE(parse_velocity_log(text, ds));
  ASSERT_EQ(ds.size(), 3u);
  syntax::SourceText source("log.txt", text);
  EXPECT_EQ(source.locate(ds[0].begin).line, 2u);
  EXPECT_EQ(ds[0].message, "a line holds three numbers: the time (s), the linear (m/s) and the angular velocity (rad/s)");
  EXPECT_EQ(ds[1].message, "the times must increase: 0 comes after a later or equal time");
  EXPECT_EQ(ds[2].message, "'fast' is not a number");
  EXPECT_EQ(source.locate(ds[2].begin).column, 3u);
}

TEST(Waypoints, ParsedAsXCommaY) {
  std::vector<syntax::Diagnostic> ds;
  auto points = parse_waypoints("0,1  -1,1.5\t2,0", ds);
  ASSERT_TRUE(points);
  ASSERT_EQ(points->size(), 3u);
  EXPECT_DOUBLE_EQ((*points)[1].x, -1);
  EXPECT_DOUBLE_EQ((*points)[1].y, 1.5);
  EXPECT_FALSE(parse_waypoints("0,1 2, 3", ds));
  ASSERT_EQ(ds.size(), 2u);
  EXPECT_EQ(ds[0].message, "a waypoint is x,y in metres with no space: 1.5,-2; not '2,'");
}

}  // namespace
}  // namespace spbd::demo
