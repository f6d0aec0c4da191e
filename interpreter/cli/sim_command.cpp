// spbd sim WORLD: run a world headless, report collisions and where each robot ends.
#include <cmath>
#include <fstream>
#include <iostream>
#include <numbers>

#include "cli/commands.h"
#include "spbd/world/headless.h"
#include "spbd/world/loader.h"
#include "spbd/world/overhead_view.h"

namespace spbd::cli {
namespace {

struct SimOptions {
  std::string world;
  double duration = 10;
  uint64_t seed = 1;
  std::vector<double> drive{0, 0};
  std::vector<double> start;
  std::string trace;  // "", "jsonl"
  std::string trace_file;
  std::string render;
  bool laser = false;
  bool realtime = false;
  unsigned threads = 0;  // 0: the world's (its `threads`, else 1)
};

// The overhead view at the end, with each robot's trail.
int render_view(const world::Simulator& sim, const SimOptions& o, std::vector<std::vector<robot::Point2D>> trails) {
  world::ViewOptions view;
  view.laser = o.laser;
  view.trails = std::move(trails);
  std::string error = world::save_png(world::render_overhead(sim, view).image, o.render);
  if (error.empty()) return kExitOk;
  std::cerr << "spbd sim: " << error << "\n";
  return kExitUsage;
}

int run_sim(const SimOptions& o) {
  world::WorldDiagnostics ds;
  world::LoadOptions load;
  if (o.start.size() == 3) load.start = robot::Pose2D{o.start[0], o.start[1], o.start[2] * std::numbers::pi / 180};
  std::optional<world::World> w = world::load_world(o.world, load, ds);
  std::cerr << ds.render();
  if (!w) return kExitDiagnostics;
  if (w->robots.empty()) std::cerr << "spbd sim: " << o.world << ": the world has no robots\n";
  if (o.threads > 0) w->threads = o.threads;
  std::ofstream file;
  if (!o.trace_file.empty()) {
    file.open(o.trace_file);
    if (!file) {
      std::cerr << "spbd sim: cannot write '" << o.trace_file << "'\n";
      return kExitUsage;
    }
  }
  std::ostream& trace = o.trace_file.empty() ? std::cout : file;
  world::Simulator sim(std::move(*w), o.seed);
  world::HeadlessRun run{o.duration, {o.drive[0], o.drive[1] * std::numbers::pi / 180}, o.realtime};
  std::vector<std::vector<robot::Point2D>> trails(sim.robot_count());
  run_headless(sim, run, [&](const world::SimEvent& e) {
    if (e.kind == world::SimEvent::Kind::Pose && !o.render.empty())
      for (size_t i = 0; i < sim.robot_count(); ++i)
        if (sim.robot(i).description().name == e.robot) trails[i].push_back({e.pose.x, e.pose.y});
    if (o.trace == "jsonl") trace << world::to_jsonl(e) << "\n";
    else if (e.kind == world::SimEvent::Kind::Collision)
      std::cout << "t=" << e.time << " " << e.robot << " collided with " << e.with << "\n";
  });
  for (size_t i = 0; i < sim.robot_count(); ++i) {
    robot::Pose2D p = sim.true_pose(i);
    char line[160];
    std::snprintf(line, sizeof line, "%s at (%.3f, %.3f) facing %.1f degrees\n",
                  sim.robot(i).description().name.c_str(), p.x, p.y, p.yaw * 180 / std::numbers::pi);
    (o.trace == "jsonl" && o.trace_file.empty() ? std::cerr : std::cout) << line;
  }
  return o.render.empty() ? kExitOk : render_view(sim, o, std::move(trails));
}

}  // namespace

Run add_sim(CLI::App& app) {
  auto* cmd = app.add_subcommand("sim", "Run a world in the simulator, without a screen.");
  auto o = std::make_shared<SimOptions>();
  cmd->add_option("world", o->world, "a Stage worldfile (.world) or a ROS map (.yaml)")->required();
  cmd->add_option("--duration", o->duration, "seconds of robot time (default 10)")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", o->seed, "the seed of all randomness (default 1)");
  cmd->add_option("--drive", o->drive, "v,w: drive every robot at v m/s turning w degrees/s")->delimiter(',')->expected(2);
  cmd->add_option("--start", o->start, "x,y,a: where the robot starts on a map (metres, degrees)")->delimiter(',')->expected(3);
  cmd->add_option("--trace", o->trace, "jsonl: one JSON object a line per robot per step")->check(CLI::IsMember({"jsonl"}));
  cmd->add_option("--trace-file", o->trace_file, "write the trace to this file instead of standard output");
  cmd->add_option("--render", o->render, "write the overhead view at the end to this PNG file");
  cmd->add_flag("--laser", o->laser, "draw the laser rays in the rendered view");
  cmd->add_flag("--realtime", o->realtime, "pace the simulation to the wall clock");
  cmd->add_option("--threads", o->threads, "threads that sense (default: the worldfile's 'threads', else 1)")
      ->check(CLI::Range(1u, 64u));
  cmd->footer("Reports each collision, and at the end where each robot is.\n"
              "Exit status: 0 done, 1 the world has errors, 2 bad usage or unwritable trace file.");
  return [o] { return run_sim(*o); };
}

}  // namespace spbd::cli
