// spbd_bench_ros: the ROS backend measured through a real master, whole processes as a
// user runs them: `rosmaster --core` on a free port, `spbd ros serve` of the example hall
// as fast as it goes (--rate 0), and this program as the robot's only client (a RosRobot).
//   - the round trip cmd_vel -> odom: from publishing a command to the first odometry
//     whose velocity moved toward it (the server applies a command at its next step);
//   - the server's pace: simulated seconds of /clock per wall second, one Pioneer;
//   - RosRobot's own cost per tick: the CPU time of sense() and act() on this thread;
//   - then against `spbd ros serve --lockstep`: a tick's round trip, from act() to the
//     end of wait(), when the frame of the next step (its command applied) has come.
// Prints medians and percentiles; bench/README.md keeps the figures.
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "../tests/support/child.h"
#include "spbd/robot/ros_robot.h"
#include "spbd/world/loader.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
}

// Turns at +0.5 and -0.5 rad/s in turn (on the spot, where nothing is in the way: going
// back and forth, the robot would wander into the crate and stall); each round trip ends
// at the first odometry whose turning speed moved toward the new command.
std::vector<double> round_trips(spbd::robot::RosRobot& robot, int n) {
  std::vector<double> ms;
  double command = 0.5;
  for (int i = 0; i < n; ++i) {
    command = -command;
    double before = robot.sense().velocity.angular;
    auto sent = Clock::now();
    robot.act({0, command});
    while (Clock::now() - sent < std::chrono::seconds(2)) {
      double now = robot.sense().velocity.angular;
      if ((now - before) * command > 1e-6) break;
    }
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - sent).count());
  }
  return ms;
}

double server_pace(spbd::robot::RosRobot& robot, double seconds) {
  robot.sense();
  double from = robot.time();
  auto begun = Clock::now();
  while (Clock::now() - begun < std::chrono::duration<double>(seconds)) {
    robot.act({0, 0.3});  // keep it turning, as the caller of a playback does
    robot.sense();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  robot.sense();
  return (robot.time() - from) / std::chrono::duration<double>(Clock::now() - begun).count();
}

std::vector<double> tick_costs(spbd::robot::RosRobot& robot, int n) {
  std::vector<double> us;
  for (int i = 0; i < n; ++i) {
    double cpu = thread_cpu_seconds();
    spbd::robot::SensorFrame f = robot.sense();
    robot.act({0, f.scans.empty() ? 0.1 : 0.2});
    us.push_back((thread_cpu_seconds() - cpu) * 1e6);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // as a tick waits between
  }
  return us;
}

// Lockstep: each tick allows one step of the world with a new command, and waits for its
// frame; the frame's turning speed must have moved toward the command.
std::vector<double> lockstep_ticks(spbd::robot::RosRobot& robot, int n, int& wrong) {
  std::vector<double> ms;
  double command = 0.5;
  for (int i = 0; i < n; ++i) {
    command = -command;
    double before = robot.sense().velocity.angular;
    auto sent = Clock::now();
    robot.act({0, command});
    robot.wait(0.1);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - sent).count());
    if ((robot.sense().velocity.angular - before) * command <= 1e-6) ++wrong;
  }
  return ms;
}

}  // namespace

int main() {
  fs::path home = fs::temp_directory_path() / ("spbd_bench_ros_" + std::to_string(::getpid()));
  fs::create_directories(home / "log");
  int port = spbd::tests::free_port();
  ::setenv("ROS_MASTER_URI", ("http://127.0.0.1:" + std::to_string(port)).c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  ::setenv("ROS_HOME", home.c_str(), 1);
  ::setenv("ROS_LOG_DIR", (home / "log").c_str(), 1);
  spbd::tests::Child master({"rosmaster", "--core", "-p", std::to_string(port)}, home / "master.log");
  std::string error;
  if (!spbd::robot::ros_init_once("spbd_bench_ros", 20, error)) return std::fprintf(stderr, "%s\n", error.c_str()), 1;
  std::string hall = std::string(SPBD_SOURCE_DIR) + "/examples/worlds/patrol.world";
  // As fast as it goes, a step takes some 40 us: stage_ros's watchdog of 0.2 s simulated
  // would stop the robot between two of this program's commands, so it is set long here.
  spbd::tests::Child server({SPBD_EXE, "ros", "serve", hall, "--rate", "0", "--watchdog", "1000"}, home / "serve.log");

  spbd::world::WorldDiagnostics ds;
  auto world = spbd::world::load_world(hall, {}, ds);
  spbd::robot::RosRobotOptions o;
  o.description = world->robots.at(0).description;
  o.connect_timeout = 20;
  auto robot = spbd::robot::RosRobot::connect(o, error);
  if (!robot) return std::fprintf(stderr, "%s\n", error.c_str()), 1;

  round_trips(*robot, 50);  // warm-up
  std::vector<double> rt = round_trips(*robot, 1000);
  std::printf("round trip cmd_vel -> odom at --rate 0 (ms, 1000): p50 %.3f  p90 %.3f  p99 %.3f  max %.3f\n", percentile(rt, 0.5),
              percentile(rt, 0.9), percentile(rt, 0.99), percentile(rt, 1.0));
  std::vector<double> paces;
  for (int i = 0; i < 5; ++i) paces.push_back(server_pace(*robot, 2.0));
  std::printf("spbd ros serve, one Pioneer, --rate 0 (x real time, 5 x 2 s): median %.0f  min %.0f  max %.0f\n",
              percentile(paces, 0.5), percentile(paces, 0.0), percentile(paces, 1.0));
  std::vector<double> cost = tick_costs(*robot, 2000);
  std::printf("RosRobot sense() + act() CPU per tick (us, 2000): p50 %.1f  p90 %.1f  p99 %.1f\n", percentile(cost, 0.5),
              percentile(cost, 0.9), percentile(cost, 0.99));
  robot.reset();
  server.stop(SIGTERM);

  // A thousand steps a second, each published: the transport's round trip without the
  // flood of --rate 0 (some 20,000 steps a second, each some ten messages).
  spbd::tests::Child paced({SPBD_EXE, "ros", "serve", hall, "--rate", "100", "--watchdog", "10"}, home / "paced.log");
  robot = spbd::robot::RosRobot::connect(o, error);
  if (!robot) return std::fprintf(stderr, "%s\n", error.c_str()), 1;
  round_trips(*robot, 50);
  rt = round_trips(*robot, 1000);
  std::printf("round trip cmd_vel -> odom at --rate 100, 1,000 steps a second (ms, 1000): p50 %.3f  p90 %.3f  p99 %.3f"
              "  max %.3f\n",
              percentile(rt, 0.5), percentile(rt, 0.9), percentile(rt, 0.99), percentile(rt, 1.0));
  robot.reset();
  paced.stop(SIGTERM);

  spbd::tests::Child lockstep({SPBD_EXE, "ros", "serve", hall, "--lockstep", "--rate", "0"}, home / "lockstep.log");
  robot = spbd::robot::RosRobot::connect(o, error);
  if (!robot) return std::fprintf(stderr, "%s\n", error.c_str()), 1;
  int wrong = 0;
  lockstep_ticks(*robot, 50, wrong);  // warm-up
  wrong = 0;
  std::vector<double> ticks = lockstep_ticks(*robot, 1000, wrong);
  std::printf("lockstep tick act() -> frame of the next step (ms, 1000): p50 %.3f  p90 %.3f  p99 %.3f  max %.3f"
              "  (%d without the command applied)\n",
              percentile(ticks, 0.5), percentile(ticks, 0.9), percentile(ticks, 0.99), percentile(ticks, 1.0), wrong);
  robot.reset();
  lockstep.stop(SIGTERM);
  master.stop(SIGTERM);
  fs::remove_all(home);
  return 0;
}
