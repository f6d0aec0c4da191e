// End to end through a real ROS master: `rosmaster --core` on a free loopback port,
// `spbd ros serve` of the example hall, and `spbd run --robot ros` playing the paper's
// experiments against it. In lockstep each must give its golden trace in process
// (tests/runs/NAME.trace): the same events at the same times, poses within 5 cm; running
// free, as Stage does, the same events. Also: a master that is not there, and sensor data
// that stop coming. Each process is started by the test and stopped by its own pid.
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "../support/child.h"
#include "../support/harness.h"

namespace {

using namespace spbd::tests;

const std::string kSource = SPBD_SOURCE_DIR;
const std::string kHall = kSource + "/examples/worlds/patrol.world";

class OverRos : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("spbd_ros_" + std::to_string(::getpid()) + "_" +
                                        testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "ros_home" / "log");
    port_ = free_port();
    ::setenv("ROS_MASTER_URI", ("http://127.0.0.1:" + std::to_string(port_)).c_str(), 1);
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::unsetenv("ROS_HOSTNAME");
    ::setenv("ROS_HOME", (dir_ / "ros_home").c_str(), 1);
    ::setenv("ROS_LOG_DIR", (dir_ / "ros_home" / "log").c_str(), 1);
    master_ = std::make_unique<Child>(std::vector<std::string>{"rosmaster", "--core", "-p", std::to_string(port_)},
                                      dir_ / "master.log");
    auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!answers(port_) && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(answers(port_)) << "rosmaster --core -p " << port_ << " did not answer within 20 s:\n"
                                << slurp(dir_ / "master.log");
  }
  void TearDown() override {
    server_.reset();
    master_.reset();
    if (!getenv("SPBD_KEEP")) fs::remove_all(dir_);  // SPBD_KEEP=1: the logs and files stay, to look into
  }

  // `spbd ros serve WORLD` at 5x real time, or with `options` (e.g. {"--lockstep"}).
  void serve(const std::string& world, std::vector<std::string> options = {"--rate", "5"}) {
    std::vector<std::string> argv{SPBD_EXE, "ros", "serve", world};
    argv.insert(argv.end(), options.begin(), options.end());
    server_ = std::make_unique<Child>(argv, dir_ / "serve.log");
  }
  void serve_in_lockstep(const std::string& world) { serve(world, {"--lockstep", "--rate", "0"}); }

  // `spbd ARGS` in the test's folder, to its end: status, standard output, standard error.
  struct Ran {
    int status;
    std::string out, err;
  };
  Ran spbd(const std::string& args, const fs::path& in = {}) {
    std::string folder = in.empty() ? dir_.string() : in.string();
    int status = run_shell("cd '" + folder + "' && '" SPBD_EXE "' " + args + " >'" + (dir_ / "stdout").string() +
                           "' 2>'" + (dir_ / "stderr").string() + "'");
    return {status, slurp(dir_ / "stdout"), slurp(dir_ / "stderr")};
  }

  fs::path dir_;
  int port_ = 0;
  std::unique_ptr<Child> master_, server_;
};

// (No std::regex here: GCC 12 warns inside it under the sanitizers, and warnings are errors.)

// A trace line "  12.30  (1.02, -0.50, 90)  where  text": its time, its pose's x, and what
// follows the pose with its runs of spaces made one; nullopt for another line.
struct TraceLine {
  double time = 0, x = 0, y = 0;
  std::string event;
};

std::optional<TraceLine> trace_line(const std::string& line) {
  std::istringstream in(line);
  TraceLine t;
  char open = 0;
  char comma = 0;
  if (!(in >> t.time >> open) || open != '(' || !(in >> t.x >> comma >> t.y) || comma != ',') return std::nullopt;
  size_t close = line.find(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(line.substr(close + 1));
  for (std::string word; rest >> word;) t.event += (t.event.empty() ? "" : " ") + word;
  return t;
}

std::vector<TraceLine> trace_lines(const std::string& trace) {
  std::vector<TraceLine> out;
  for (const std::string& l : lines_of(trace))
    if (auto t = trace_line(l)) out.push_back(*t);
  return out;
}

// A trace's events without their times and poses: what happened, where in the text, in order.
std::vector<std::string> events_of(const std::string& trace) {
  std::vector<std::string> out;
  for (const TraceLine& t : trace_lines(trace)) out.push_back(t.event);
  return out;
}

// The golden trace's command line, lines and expected events for tests/runs/NAME.
struct Golden {
  std::string args;
  std::vector<TraceLine> lines;
  std::vector<std::string> events;
  int status = 0;
};

Golden golden(const std::string& name) {
  Golden g;
  g.args = slurp(fs::path(kSource) / "tests" / "runs" / (name + ".args"));
  while (!g.args.empty() && (g.args.back() == '\n' || g.args.back() == ' ')) g.args.pop_back();
  std::string trace = slurp(fs::path(kSource) / "tests" / "runs" / (name + ".trace"));
  g.lines = trace_lines(trace);
  g.events = events_of(trace);
  size_t exit = trace.find("exit: ");
  if (exit != std::string::npos) g.status = std::stoi(trace.substr(exit + 6));
  return g;
}

// The world file of a command line's --world.
std::string world_of(const std::string& args) {
  std::istringstream in(args);
  for (std::string word; in >> word;)
    if (word == "--world" && in >> word) return word;
  return "";
}

// Two runs are one: the same events at the same times, poses within 5 cm.
void expect_same_run(const std::vector<TraceLine>& got, const std::vector<TraceLine>& want, const std::string& out) {
  ASSERT_EQ(got.size(), want.size()) << out;
  for (size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].event, want[k].event) << "line " << k + 1 << " of\n" << out;
    EXPECT_NEAR(got[k].time, want[k].time, 1e-9) << "line " << k + 1 << " of\n" << out;
    EXPECT_LE(std::hypot(got[k].x - want[k].x, got[k].y - want[k].y), 0.05) << "line " << k + 1 << " of\n" << out;
  }
}

// In lockstep the simulator steps as spbd's playback ticks: the run over ROS is the run
// in process, line by line (a pose's round trip through ROS messages aside).
class InLockstep : public OverRos, public testing::WithParamInterface<const char*> {};

TEST_P(InLockstep, AGoldenRunOverRosIsItsRunInProcess) {
  Golden g = golden(GetParam());
  ASSERT_GE(g.events.size(), 3u) << "tests/runs/" << GetParam() << ".trace has no events";
  serve_in_lockstep(kSource + "/" + world_of(g.args));
  Ran r = spbd("run " + g.args + " --robot ros", kSource);
  EXPECT_EQ(r.status, g.status) << r.out << r.err << "\nthe server said:\n" << slurp(dir_ / "serve.log");
  expect_same_run(trace_lines(r.out), g.lines, r.out + r.err);
}

// The paper's five experiments in the hall (laser, fiducials), and a goto between the UoA
// lab's tables (a Pioneer 2-DX with its laser and sixteen sonars).
INSTANTIATE_TEST_SUITE_P(Runs, InLockstep,
                         testing::Values("t01_move_until_obstacle", "t02_trajectory_following", "t03_naive_tracking",
                                         "t04_brave_patrolling", "t05_square", "lab_beside_the_table"));

// Sonars (sensor_msgs/PointCloud, as RosAria's) and bumpers (spbd_msgs/Bumpers) reach a
// ROS robot as the simulator gives them: a robot with sonars alone, and one with no range
// sensor at all (it knows the wall by its bumper), each feel their way as in process.
class SensedOverRos : public OverRos, public testing::WithParamInterface<const char*> {};

TEST_P(SensedOverRos, OnlyByItsSonarsOrItsBumpersTheRobotFeelsItsWayAsInProcess) {
  std::string world = kSource + "/tests/ros/" + GetParam() + ".world";
  spit(dir_ / "feel.task", "task feel {\n  forward until adjacent(front)\n  backward until movedBy(0.3)\n"
                           "  turn_left until turnedBy(90)\n  forward until movedBy(0.5)\n}\n");
  Ran in_process = spbd("run feel.task --world '" + world + "' --max-time 60");
  ASSERT_EQ(in_process.status, 0) << in_process.out << in_process.err;
  ASSERT_NE(in_process.out.find("adjacent(front) holds"), std::string::npos) << in_process.out;
  serve_in_lockstep(world);
  Ran r = spbd("run feel.task --world '" + world + "' --max-time 60 --robot ros");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  expect_same_run(trace_lines(r.out), trace_lines(in_process.out), r.out + "\nin process:\n" + in_process.out);
}

INSTANTIATE_TEST_SUITE_P(Worlds, SensedOverRos, testing::Values("sonar_room", "blind_room"));

// Running free, as Stage does, the simulator does not wait for spbd's ticks, so times and
// poses differ by a tick or so: the same outcome and events (for tasks that do not chase).
class RunningFree : public OverRos, public testing::WithParamInterface<const char*> {};

TEST_P(RunningFree, APaperExperimentOverRosHasItsEventsInProcess) {
  serve(kHall);
  Golden g = golden(GetParam());
  ASSERT_GE(g.events.size(), 3u) << "tests/runs/" << GetParam() << ".trace has no events";
  Ran r = spbd("run " + g.args + " --robot ros", kSource);
  EXPECT_EQ(r.status, g.status) << r.out << r.err << "\nthe server said:\n" << slurp(dir_ / "serve.log");
  EXPECT_EQ(events_of(r.out), g.events) << r.out << r.err;
}

INSTANTIATE_TEST_SUITE_P(Runs, RunningFree, testing::Values("t01_move_until_obstacle", "t05_square"));

// The x at which a run's last trace line leaves its robot: "  12.30  (1.02, -0.50, 90)  ...".
double last_x(const std::string& trace) {
  std::optional<TraceLine> last = lines_of(trace).empty() ? std::nullopt : trace_line(lines_of(trace).back());
  return last ? last->x : 1e9;
}

// Two spbd processes, one robot each, one master: each drives at the other until it is
// adjacent, so each must have seen the other in its laser (the walls are 4 m beyond). In
// lockstep the world waits for both, so they meet at the middle, as in one process.
TEST_F(OverRos, TwoRobotsTwoProcessesOneMasterSeeEachOther) {
  std::string world = kSource + "/tests/ros/two_robots.world";
  serve_in_lockstep(world);
  spit(dir_ / "meet.task", "task meet { forward until adjacent(front) }\n");
  std::vector<std::string> common{SPBD_EXE, "run", (dir_ / "meet.task").string(), "--world", world, "--max-time", "60"};
  std::vector<std::string> east = common, west = common;
  east.insert(east.end(), {"--robot", "ros:robot_0"});
  west.insert(west.end(), {"--robot", "ros:robot_1"});
  Child a(east, dir_ / "east.log"), b(west, dir_ / "west.log");
  EXPECT_EQ(a.wait(), 0) << slurp(dir_ / "east.log");
  EXPECT_EQ(b.wait(), 0) << slurp(dir_ / "west.log");
  std::string ea = slurp(dir_ / "east.log"), we = slurp(dir_ / "west.log");
  EXPECT_NE(ea.find("adjacent(front) holds"), std::string::npos) << ea;
  EXPECT_NE(we.find("adjacent(front) holds"), std::string::npos) << we;
  EXPECT_LT(last_x(ea), 2.0) << ea;  // short of the middle: it met the other robot, not the east wall
  EXPECT_GT(last_x(we), 2.0) << we;
  EXPECT_NEAR(last_x(ea) + last_x(we), 4.0, 0.02) << ea << we;  // they met halfway, at the same tick
}

// A number field of a topic's next message, as `rostopic echo` reads it (a ROS tool that
// only listens, so that it cannot stop the robot itself).
double echoed(const fs::path& dir, const std::string& field) {
  std::string out = dir / "echo.txt";
  run_shell("/usr/bin/python3 /usr/bin/rostopic echo -n 1 " + field + " >'" + out + "' 2>&1");
  std::string said = slurp(out);
  try {
    return std::stod(said);
  } catch (...) {
    ADD_FAILURE() << "rostopic echo " << field << " said: " << said;
    return 1e9;
  }
}

// The robot's turning speed now, from its odometry.
double turning_speed(const fs::path& dir) { return echoed(dir, "/odom/twist/twist/angular/z"); }

// stage_ros's reset_positions, called with ROS's own `rosservice`: the robot that drove a
// metre north stands at its start again.
TEST_F(OverRos, ResetPositionsPutsTheRobotBackAtItsStart) {
  serve(kHall);
  spit(dir_ / "a.task", "task a { forward until movedBy(1) }\n");
  Ran r = spbd("run a.task --robot ros --world '" + kHall + "'");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const std::string north = "/base_pose_ground_truth/pose/pose/position/y";
  EXPECT_GT(echoed(dir_, north), 0.95);  // a metre, and what it coasted as it stopped
  ASSERT_EQ(run_shell("/usr/bin/python3 /usr/bin/rosservice call /reset_positions >'" + (dir_ / "call.txt").string() +
                      "' 2>&1"),
            0)
      << slurp(dir_ / "call.txt");
  EXPECT_NEAR(echoed(dir_, north), 0.0, 1e-6);
}

// Killed outright mid-motion, spbd cannot stop the robot: its commands go quiet and
// the simulator's watchdog (0.2 s simulated) does.
TEST_F(OverRos, AKilledPlaybackLeavesTheRobotStillWithinTheWatchdog) {
  serve(kHall);
  spit(dir_ / "far.task", "task far { turn_left until turnedBy(36000) }\n");
  Child run({SPBD_EXE, "run", (dir_ / "far.task").string(), "--robot", "ros", "--world", kHall}, dir_ / "run.log");
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (slurp(dir_ / "run.log").find("turn_left until") == std::string::npos && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // until it is under way
  EXPECT_GT(turning_speed(dir_), 0.4) << slurp(dir_ / "run.log");  // turning at 0.5 rad/s
  EXPECT_EQ(run.stop(SIGKILL), 128 + SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // 2.5 s simulated
  EXPECT_EQ(turning_speed(dir_), 0.0);
}

// A compiled task's motions: "forward movedBy" and its amount, in the text's units.
struct Motion {
  std::string what;
  double amount = 0;
};

// "  forward until movedBy(0.55) @(...) ..." -> {"forward movedBy", 0.55}.
std::vector<Motion> motions_of(const std::string& task) {
  std::vector<Motion> out;
  for (const std::string& line : lines_of(task)) {
    std::istringstream in(line);
    std::string state, until, guard;
    if (!(in >> state >> until >> guard) || until != "until") continue;
    size_t open = guard.find('(');
    if (open == std::string::npos) continue;
    out.push_back({state + " " + guard.substr(0, open), std::stod(guard.substr(open + 1))});
  }
  return out;
}

// A demonstration on a ROS robot, kept by `rosbag record` (ROS's own tool), becomes a
// recording from the bag's own data, compiles to a task of the same motions, and plays back.
TEST_F(OverRos, ARosbagDemonstrationBecomesATaskThatPlaysBack) {
  serve(kHall);
  Child bag({"/usr/bin/python3", "/usr/bin/rosbag", "record", "-O", (dir_ / "demo.bag").string(), "/cmd_vel", "/odom",
             "/base_scan", "/base_pose_ground_truth", "/fiducials"},
            dir_ / "bag.log");
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  fs::path active = dir_ / "demo.bag.active";  // the bag while rosbag writes it
  while (!fs::exists(active) && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // until rosbag records
  ASSERT_TRUE(fs::exists(active)) << slurp(dir_ / "bag.log");
  spit(dir_ / "drive.txt", "forward 2\nturn_left 3\nforward 1.5\n");
  Ran live = spbd("demo record --robot ros --world '" + kHall + "' --drive drive.txt -o live.json");
  ASSERT_EQ(live.status, 0) << live.out << live.err;
  EXPECT_EQ(bag.stop(SIGINT), 0) << slurp(dir_ / "bag.log");  // rosbag closes the bag on SIGINT
  // ... in its recorder, a child that may still be closing it when `rosbag` has exited:
  // the bag is whole once demo.bag.active has become demo.bag.
  until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while ((fs::exists(active) || !fs::exists(dir_ / "demo.bag")) && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(dir_ / "demo.bag")) << slurp(dir_ / "bag.log");

  Ran imported = spbd("demo record --rosbag demo.bag --world '" + kHall + "' -o bag.json");
  ASSERT_EQ(imported.status, 0) << imported.out << imported.err;
  EXPECT_NE(imported.out.find("(the velocity log ended)"), std::string::npos) << imported.out;
  Ran compiled = spbd("demo compile bag.json --name from_bag -o from_bag.task");
  ASSERT_EQ(compiled.status, 0) << compiled.err;
  ASSERT_EQ(spbd("demo compile live.json --name live -o live.task").status, 0);
  // The bag's data are the live recording's: the same motions, to within a tick of each.
  std::vector<Motion> from_bag = motions_of(slurp(dir_ / "from_bag.task"));
  std::vector<Motion> live_motions = motions_of(slurp(dir_ / "live.task"));
  ASSERT_EQ(from_bag.size(), 3u) << slurp(dir_ / "from_bag.task");
  ASSERT_EQ(live_motions.size(), 3u) << slurp(dir_ / "live.task");
  const char* expected[] = {"forward movedBy", "turn_left turnedBy", "forward movedBy"};
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(from_bag[k].what, expected[k]) << slurp(dir_ / "from_bag.task");
    EXPECT_EQ(live_motions[k].what, expected[k]);
    EXPECT_NEAR(from_bag[k].amount, live_motions[k].amount, k == 1 ? 10 : 0.1)
        << slurp(dir_ / "from_bag.task") << slurp(dir_ / "live.task");
  }
  EXPECT_NEAR(from_bag[0].amount, 0.5, 0.2);  // 2 s at 0.3 m/s, less the start
  EXPECT_NEAR(from_bag[1].amount, 80, 15);    // 3 s at 0.5 rad/s, less the start
  Ran played = spbd("run from_bag.task --world '" + kHall + "' --max-time 60");
  EXPECT_EQ(played.status, 0) << played.out << played.err;
  EXPECT_NE(played.out.find("completed"), std::string::npos) << played.out;
}

TEST_F(OverRos, ABagWithoutTheTopicSaysWhichTopicsItHas) {
  spit(dir_ / "not.bag", "this is not a bag\n");
  Ran r = spbd("demo record --rosbag not.bag -o r.json");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("spbd demo record: not.bag: not a ROS bag that can be read"), std::string::npos) << r.err;
  int written = run_shell("cd '" + dir_.string() + "' && /usr/bin/python3 -c \"import rosbag; from geometry_msgs.msg import "
                          "Twist; b = rosbag.Bag('t.bag', 'w'); import rospy; b.write('/cmd_vel', Twist(), "
                          "rospy.Time(1)); b.close()\"");
  ASSERT_EQ(written, 0);
  r = spbd("demo record --rosbag t.bag -o r.json");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "spbd demo record: t.bag: no odometry on /odom (the bag has /cmd_vel; --odom names another)\n");
}

// A demonstration in a bag, golden: a drive of a metre north, a quarter turn left, half a
// metre west, written by python3-rosbag with its odometry, true pose and laser at 10 Hz
// (an empty hall: every beam at its range), then `demo record --rosbag` and `demo
// compile`: the task is tests/ros/from_bag.task (SPBD_UPDATE_GOLDENS=1 rewrites it).
TEST_F(OverRos, ABagsDemonstrationCompilesToItsGoldenTask) {
  spit(dir_ / "write.py", R"py(import math, rosbag, rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan
bag = rosbag.Bag('drive.bag', 'w')
x = y = yaw = 0.0  # odometry: zero where the robot starts, at (0, 0) facing north in the hall
for k in range(120):
    t = rospy.Time(10 + 0.1 * k)
    v, w = (0.25, 0.0) if k < 40 else (0.0, 0.5) if k < 71 else (0.25, 0.0) if k < 91 else (0.0, 0.0)
    command = Twist()
    command.linear.x, command.angular.z = v, w
    bag.write('/cmd_vel', command, t)
    for topic, (px, py, pyaw) in (('/odom', (x, y, yaw)), ('/base_pose_ground_truth', (-y, x, yaw + math.pi / 2))):
        odom = Odometry()
        odom.header.stamp = t
        odom.pose.pose.position.x, odom.pose.pose.position.y = px, py
        odom.pose.pose.orientation.z, odom.pose.pose.orientation.w = math.sin(pyaw / 2), math.cos(pyaw / 2)
        odom.twist.twist.linear.x, odom.twist.twist.angular.z = v, w
        bag.write(topic, odom, t)
    scan = LaserScan(angle_min=-math.pi / 2, angle_max=math.pi / 2, angle_increment=math.pi / 179, range_min=0.0,
                     range_max=8.0, ranges=[float('inf')] * 180)
    scan.header.stamp = t
    bag.write('/base_scan', scan, t)
    x, y, yaw = x + v * 0.1 * math.cos(yaw), y + v * 0.1 * math.sin(yaw), yaw + w * 0.1
bag.close()
)py");
  ASSERT_EQ(run_shell("cd '" + dir_.string() + "' && /usr/bin/python3 write.py >py.log 2>&1"), 0) << slurp(dir_ / "py.log");
  Ran r = spbd("demo record --rosbag drive.bag --world '" + kHall + "' -o drive.json");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  Ran compiled = spbd("demo compile drive.json --name from_bag -o from_bag.task");
  ASSERT_EQ(compiled.status, 0) << compiled.err;
  expect_golden(fs::path(kSource) / "tests" / "ros" / "from_bag.task", slurp(dir_ / "from_bag.task"), "the bag's task");
}

// A bag's sonars (RosAria's point cloud) and bumpers are what the predicates of its
// demonstration see: the robot of the sonar room starts 5 cm from something straight
// ahead, then, turning, has its back bumper pressed. The bag is written with
// python3-rosbag and spbd_msgs' Python module.
TEST_F(OverRos, ABagsSonarsAndBumpersAreWhatItsDemonstrationSees) {
  spit(dir_ / "write.py", R"py(import math, rosbag, rospy
from geometry_msgs.msg import Point32, Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud
from spbd_msgs.msg import Bumpers
# tests/ros/sonar_room.world's transducers: x, y, degrees
ring = [(0.075, 0.130, 90), (0.115, 0.115, 50), (0.150, 0.080, 30), (0.170, 0.025, 10),
        (0.170, -0.025, -10), (0.150, -0.080, -30), (0.115, -0.115, -50), (0.075, -0.130, -90),
        (-0.155, -0.130, -90), (-0.195, -0.115, -130), (-0.230, -0.080, -150), (-0.250, -0.025, -170),
        (-0.250, 0.025, 170), (-0.230, 0.080, 150), (-0.195, 0.115, 130), (-0.155, 0.130, 90)]
bag = rosbag.Bag('sensed.bag', 'w')
for k in range(30):
    t = rospy.Time(1 + 0.1 * k)
    odom = Odometry()
    odom.header.stamp = t
    odom.pose.pose.orientation.w = 1
    bag.write('/odom', odom, t)
    cloud = PointCloud()
    cloud.header.stamp = t
    for i, (x, y, a) in enumerate(ring):
        r = 0.05 if i in (3, 4) else 5.0  # something 5 cm ahead; nothing else within 5 m
        cloud.points.append(Point32(x + r * math.cos(math.radians(a)), y + r * math.sin(math.radians(a)), 0))
    bag.write('/sonar', cloud, t)
    bumped = Bumpers()
    bumped.header.stamp = t
    bumped.back = k >= 10
    bag.write('/bumpers', bumped, t)
    command = Twist()
    command.angular.z = 0.5 if k >= 5 else 0.0
    bag.write('/cmd_vel', command, t)
bag.close()
)py");
  ASSERT_EQ(run_shell("cd '" + dir_.string() + "' && PYTHONPATH='" SPBD_ROS_PY "' /usr/bin/python3 write.py >py.log 2>&1"), 0)
      << slurp(dir_ / "py.log");
  std::string world = kSource + "/tests/ros/sonar_room.world";
  Ran r = spbd("demo record --rosbag sensed.bag --world '" + world + "' -o sensed.json");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  std::vector<std::string> transitions;
  for (const std::string& line : lines_of(slurp(dir_ / "sensed.json")))
    if (line.find("\"type\":\"transition\"") != std::string::npos) transitions.push_back(line);
  ASSERT_GE(transitions.size(), 2u) << slurp(dir_ / "sensed.json");
  auto saw = [](const std::string& transition, const std::string& atom) {
    return transition.find("\"text\":\"" + atom + "\"") != std::string::npos;
  };
  EXPECT_TRUE(saw(transitions[0], "adjacent(front)")) << transitions[0];
  EXPECT_FALSE(saw(transitions[0], "adjacent(back)")) << transitions[0];
  EXPECT_TRUE(saw(transitions.back(), "adjacent(back)")) << transitions.back();
}

// A real robot's description from ROS parameters (here set with `rosparam`, as a launch
// file or `rosparam load robot.yaml` would): a footprint reaching 0.6 m ahead stops the
// robot before the crate sooner than the Pioneer 2-DX taken without it. A description
// without its footprint is an error naming the parameter.
TEST_F(OverRos, TheRobotsDescriptionComesFromRosParameters) {
  serve_in_lockstep(kHall);
  spit(dir_ / "a.task", "task a { forward until adjacent(front) }\n");
  auto last_y = [](const std::string& out) {
    std::vector<TraceLine> lines = trace_lines(out);
    return lines.empty() ? -1.0 : lines.back().y;
  };
  Ran pioneer = spbd("run a.task --robot ros");
  ASSERT_EQ(pioneer.status, 0) << pioneer.out << pioneer.err;
  auto rosparam = [&](const std::string& args) {
    return run_shell("/usr/bin/python3 /usr/bin/rosparam " + args + " >>'" + (dir_ / "rosparam.txt").string() + "' 2>&1");
  };
  ASSERT_EQ(rosparam("set /spbd_robot '{footprint: [[0.6, 0.2], [-0.2, 0.2], [-0.2, -0.2], [0.6, -0.2]], "
                     "laser: {mount: [0.03, 0, 0], range: [0, 8], fov: 180, samples: 180}}'"),
            0)
      << slurp(dir_ / "rosparam.txt");
  ASSERT_EQ(run_shell("/usr/bin/python3 /usr/bin/rosservice call /reset_positions >/dev/null 2>&1"), 0);
  Ran long_one = spbd("run a.task --robot ros");
  ASSERT_EQ(long_one.status, 0) << long_one.out << long_one.err;
  EXPECT_LT(last_y(long_one.out), last_y(pioneer.out) - 0.25) << pioneer.out << long_one.out;
  ASSERT_EQ(rosparam("delete /spbd_robot"), 0);
  ASSERT_EQ(rosparam("set /spbd_robot '{laser: {range: [0, 8]}}'"), 0) << slurp(dir_ / "rosparam.txt");
  Ran wrong = spbd("run a.task --robot ros");
  EXPECT_EQ(wrong.status, 1);
  EXPECT_EQ(wrong.err, "--robot ros: the ROS parameter /spbd_robot/footprint: missing (a list of [x, y] corners in "
                       "metres)\n");
}

// The REPL on a ROS robot: a drive command moves it, and show says where it got to.
TEST_F(OverRos, TheReplDrivesARosRobot) {
  serve(kHall);
  spit(dir_ / "commands.txt", "forward 0.5\nshow\n");
  Ran r = spbd("repl --robot ros --world '" + kHall + "' --echo -e commands.txt");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("move_by(0.5) done"), std::string::npos) << r.out << r.err;
  size_t at = r.out.find("robot pioneer at (");
  ASSERT_NE(at, std::string::npos) << r.out;
  std::istringstream pose(r.out.substr(at + 18));
  double x = 0, y = 0;
  char comma = 0;
  pose >> x >> comma >> y;
  EXPECT_NEAR(y, 0.5, 0.1) << r.out;  // the hall's robot starts at the origin, facing north
}

// --map-topic: goto plans on the map `spbd ros serve` publishes on /map, as map_server
// would, with no world file: around the pillar that stands on the straight line.
TEST_F(OverRos, GotoPlansOnTheMapOfAMapTopic) {
  serve_in_lockstep(kHall);
  spit(dir_ / "go.task", "task go { goto(10, 4) }\n");
  Ran blind = spbd("run go.task --robot ros");
  EXPECT_EQ(blind.status, 1);
  EXPECT_NE(blind.out.find("error: goto needs a map of the world to plan on"), std::string::npos) << blind.out;
  Ran r = spbd("run go.task --robot ros --map-topic /map --max-time 120");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  std::vector<TraceLine> lines = trace_lines(r.out);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().event, "completed");
  EXPECT_LT(std::hypot(lines.back().x - 10, lines.back().y - 4), 0.15) << r.out;
}

// A map that spbd cannot take, published latched by `rostopic pub`: the error says why.
TEST_F(OverRos, ARotatedMapOnTheTopicIsAClearError) {
  serve(kHall);
  Child tilted({"/usr/bin/python3", "/usr/bin/rostopic", "pub", "-l", "/tilted", "nav_msgs/OccupancyGrid",
                "{info: {resolution: 0.05, width: 2, height: 2, origin: {orientation: {z: 0.3826834, w: 0.9238795}}}, "
                "data: [0, 0, 0, 0]}"},
               dir_ / "pub.log");
  spit(dir_ / "go.task", "task go { goto(1, 1) }\n");
  Ran r = spbd("run go.task --robot ros --map-topic /tilted");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--map-topic /tilted: the map on /tilted: its origin is rotated (by 45 degrees), which spbd "
                       "does not support"),
            std::string::npos)
      << r.err << slurp(dir_ / "pub.log");
  r = spbd("run go.task --robot ros --map-topic /none");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--map-topic /none: no map on /none within 5 s"), std::string::npos) << r.err;
}

// What RViz needs to draw the world's robots on its map: TF from "map" to each robot's
// laser, looked up with tf2_ros (python3-tf2-ros), as RViz looks it up. Two robots: each
// in its robot_N/ frames, where the world puts it, its laser where its mount says.
TEST_F(OverRos, TheTransformTreePlacesEachRobotsLaserOnTheMap) {
  serve(kSource + "/tests/ros/two_robots.world");
  spit(dir_ / "look.py", R"py(import rospy, tf2_ros
rospy.init_node('look', anonymous=True)
tf = tf2_ros.Buffer()
tf2_ros.TransformListener(tf)
for robot in ('robot_0', 'robot_1'):
    t = tf.lookup_transform('map', robot + '/base_laser_link', rospy.Time(0), rospy.Duration(20)).transform
    print(robot, round(t.translation.x, 3), round(t.translation.y, 3), round(t.rotation.z, 3), round(t.rotation.w, 3))
)py");
  ASSERT_EQ(run_shell("cd '" + dir_.string() + "' && /usr/bin/python3 look.py >looked.txt 2>&1"), 0)
      << slurp(dir_ / "looked.txt") << slurp(dir_ / "serve.log");
  // east_bound at (0, 0) facing east, west_bound at (4, 0) facing west; lasers 3 cm ahead.
  EXPECT_EQ(slurp(dir_ / "looked.txt"), "robot_0 0.03 0.0 0.0 1.0\nrobot_1 3.97 0.0 1.0 0.0\n");
}

// The studio on a ROS robot, spoken to as its page speaks to it (httplib, its HTTP API): a
// drive command and a task each move the robot, and the state says where it got to.
TEST_F(OverRos, TheStudioDrivesARosRobot) {
  serve(kHall);
  spit(dir_ / "hops.task", "task hop { forward until movedBy(0.3) }\n");
  int port = free_port();
  Child studio({SPBD_EXE, "studio", (dir_ / "hops.task").string(), "--robot", "ros", "--world", kHall, "--port",
                std::to_string(port)},
               dir_ / "studio.log");
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!answers(port) && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(answers(port)) << slurp(dir_ / "studio.log");
  httplib::Client page("127.0.0.1", port);
  // The state once the studio is idle again (or after 30 s of wall time).
  auto settled = [&] {
    nlohmann::json state;
    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    do {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      auto res = page.Get("/api/state");
      if (res && res->status == 200) state = nlohmann::json::parse(res->body);
    } while ((state.empty() || state["mode"] != "idle") && std::chrono::steady_clock::now() < deadline);
    return state;
  };
  auto drove = page.Post("/api/drive", R"j({"command": "move_by", "values": [0.5]})j", "application/json");
  ASSERT_TRUE(drove) << slurp(dir_ / "studio.log");
  ASSERT_EQ(drove->status, 200) << drove->body;
  nlohmann::json state = settled();
  EXPECT_NEAR(state["robot"]["pose"]["y"].get<double>(), 0.5, 0.1) << state.dump() << slurp(dir_ / "studio.log");
  auto ran = page.Post("/api/run", R"j({"task": "hop"})j", "application/json");
  ASSERT_TRUE(ran);
  ASSERT_EQ(ran->status, 200) << ran->body;
  state = settled();
  EXPECT_NE(state["outcome"].get<std::string>().find("completed"), std::string::npos) << state.dump();
  EXPECT_NEAR(state["robot"]["pose"]["y"].get<double>(), 0.8, 0.1) << state.dump();
  EXPECT_EQ(studio.stop(SIGINT), 0) << slurp(dir_ / "studio.log");
}

TEST_F(OverRos, NoMasterIsAClearErrorNotAHang) {
  master_->stop(SIGTERM);
  spit(dir_ / "a.task", "task a { forward until movedBy(1) }\n");
  Ran r = spbd("run a.task --robot ros");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--robot ros: no ROS master answers at http://127.0.0.1:" + std::to_string(port_)),
            std::string::npos)
      << r.err;
}

TEST_F(OverRos, NoRobotOnTheTopicsSaysWhichTopic) {
  spit(dir_ / "a.task", "task a { forward until movedBy(1) }\n");
  Ran r = spbd("run a.task --robot ros:robot_7");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no odometry on /robot_7/odom within 5 s"), std::string::npos) << r.err;
  serve(kHall);  // a stage_ros robot is there; RosAria's topics are not
  r = spbd("run a.task --robot ros --ros-topics rosaria");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no odometry on /RosAria/pose within 5 s"), std::string::npos) << r.err;
  EXPECT_EQ(spbd("run a.task --robot ros --ros-topics stage").status, 2);
  r = spbd("run a.task --robot ros --ros-topics stage_ros,odom=wheels/odom");  // a topic renamed
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no odometry on /wheels/odom within 5 s"), std::string::npos) << r.err;
}

// The server ends after 15 simulated seconds (3 s of wall time): its odometry stops, and
// so does /clock. Playback turns until then, and ends with the error some ticks after.
TEST_F(OverRos, StaleSensorDataEndPlaybackAndSayWhich) {
  serve(kHall, {"--rate", "5", "--max-time", "15"});
  spit(dir_ / "far.task", "task far { turn_left until turnedBy(3600) }\n");
  Ran r = spbd("run far.task --robot ros --world '" + kHall + "'");
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  std::optional<TraceLine> stale;
  for (const std::string& l : lines_of(r.out))
    if (auto t = trace_line(l); t && t->event.rfind("error: sensor data stale: no /odom for", 0) == 0) stale = t;
  ASSERT_TRUE(stale) << r.out << r.err;
  EXPECT_GT(stale->time, 8.0) << "it should have turned for a while first:\n" << r.out;
}

}  // namespace
