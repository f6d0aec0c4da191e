// spbd ros serve WORLD: the simulator as stage_ros-compatible ROS robots, on the master at
// ROS_MASTER_URI, until Ctrl-C (or SIGTERM); every robot is stopped at the end.
#include <atomic>
#include <csignal>
#include <iostream>

#include "cli/commands.h"
#include "spbd/world/loader.h"
#include "spbd/world/ros_server.h"
#include "spbd/world/simulator.h"

namespace spbd::cli {
namespace {

struct ServeOptions {
  std::string world;
  uint64_t seed = 1;
  world::RosServeOptions serve;
};

std::atomic<bool> stopping{false};
extern "C" void on_serve_signal(int) { stopping = true; }

int serve(const ServeOptions& o) {
  world::WorldDiagnostics ds;
  std::optional<world::World> w = world::load_world(o.world, {}, ds);
  std::cerr << ds.render();
  if (!w) return kExitDiagnostics;
  if (w->robots.empty()) return std::cerr << "spbd ros serve: " << o.world << ": the world has no robot\n", kExitDiagnostics;
  world::Simulator sim(std::move(*w), o.seed);
  std::signal(SIGINT, on_serve_signal);
  std::signal(SIGTERM, on_serve_signal);
  std::cout << "spbd ros serve: " << o.world << ", " << sim.robot_count() << (sim.robot_count() == 1 ? " robot" : " robots")
            << (sim.robot_count() > 1 ? " (robot_0/ ...)" : "") << ", at " << o.serve.rate << "x" << (o.serve.lockstep ? ", in lockstep with its clients" : "")
            << " (Ctrl-C stops it)"
            << std::endl;
  std::string error;
  if (!world::serve_over_ros(sim, o.serve, [] { return stopping.load(); }, error))
    return std::cerr << "spbd ros serve: " << error << "\n", kExitUsage;
  return kExitOk;
}

}  // namespace

Run add_ros(CLI::App& app) {
  auto* ros = app.add_subcommand("ros", "ROS 1: serve the simulator's robots to ROS nodes.");
  ros->require_subcommand(1);
  auto* cmd = ros->add_subcommand("serve", "The world's robots as stage_ros offers them: cmd_vel in; odom, "
                                           "base_pose_ground_truth, base_scan, fiducials, TF, /clock and /map out.");
  auto o = std::make_shared<ServeOptions>();
  cmd->add_option("world", o->world, "a Stage worldfile (.world) or a ROS map (.yaml)")->required();
  cmd->add_option("--rate", o->serve.rate, "simulated seconds per wall second (default 1; 0: as fast as it goes)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--watchdog", o->serve.watchdog,
                  "simulated seconds without cmd_vel before a robot is stopped (default 0.2, as stage_ros)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-time", o->serve.max_time, "end after this many simulated seconds (default: at Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--lockstep", o->serve.lockstep,
                "step only as far as every robot's spbd client allows (spbd_msgs/Lockstep): playback over ROS "
                "then ticks exactly as in process; the world waits for a client for each robot");
  cmd->add_option("--seed", o->seed, "the seed of all randomness (default 1)");
  cmd->footer("The master is ROS_MASTER_URI's. With several robots, robot N's topics are robot_N/cmd_vel, ...\n"
              "Exit status: 0 after Ctrl-C or --max-time, 1 world errors, 2 no master or usage.");
  return [o] { return serve(*o); };
}

}  // namespace spbd::cli
