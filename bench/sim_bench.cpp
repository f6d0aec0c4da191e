// Benchmarks of the simulator: one Pioneer (simple.world's own: a 180-beam SICK laser
// and 16 sonars, with a fiducial finder) wandering in Stage's cave, and 100 of them, at
// 100 ms steps: times faster than real time. `--memory=N` instead runs N robots for a simulated minute and
// prints the process's peak memory (max RSS); `--digest=N STEPS` prints a digest of every
// frame of N robots wandering for STEPS steps (to compare versions bit for bit).
// `--threads=T` (before the others) senses on T threads (the world's `threads`; 1 by default);
// `--lanes=L` (before the others, after --threads) lets sensing use vector lanes at most L
// wide (the world's `max_lanes`: 8 for AVX-512, 4 for AVX2, 1 for none; 8 by default).
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>

#include "spbd/world/loader.h"
#include "spbd/world/simulator.h"

namespace fs = std::filesystem;
using namespace spbd;

namespace {

unsigned g_threads = 1;  // --threads=T
unsigned g_lanes = 8;    // --lanes=L

// Is there room for a robot at (x, y): no wall within `radius`?
bool room_at(const world::OccupancyGrid& g, double x, double y, double radius) {
  for (double dy = -radius; dy <= radius; dy += g.resolution())
    for (double dx = -radius; dx <= radius; dx += g.resolution())
      if (g.occupied_at(x + dx, y + dy)) return false;
  return true;
}

// The cave of Stage's simple.world, with `robots` copies of its first Pioneer (r0:
// sonars and laser, and a fiducial finder), heading 45 degrees, on the free points of a
// 0.7 m lattice taken row by row from the lower left (the cave has room for 100 and more).
world::World cave(int robots) {
  fs::path simple = fs::path(SPBD_SOURCE_DIR) / ".." / "shared" / "stage-worlds" / "simple.world";
  world::WorldDiagnostics ds;
  auto w = world::load_world(simple.string(), {}, ds);
  if (!w || w->robots.empty()) {
    std::fprintf(stderr, "cannot load %s:\n%s", simple.c_str(), ds.render().c_str());
    std::abort();
  }
  world::RobotSpec pioneer = w->robots.front();
  // The Pioneer has a fiducial finder too: spbd's Pioneer 3-DX's (8 m, 180
  // degrees, ids read to 5 m); each robot carries pioneer.inc's marker (fiducial_return 1).
  for (const auto& s : world::pioneer3dx("p3dx").sensors)
    if (s.kind == robot::SensorDescription::Kind::Fiducial) pioneer.description.sensors.push_back(s);
  if (pioneer.fiducial_return <= 0) std::abort();
  w->robots.clear();
  for (int row = 0; row < 22 && static_cast<int>(w->robots.size()) < robots; ++row)
    for (int col = 0; col < 22 && static_cast<int>(w->robots.size()) < robots; ++col) {
      double x = -7.35 + 0.7 * col, y = -7.35 + 0.7 * row;
      if (!room_at(w->grid, x, y, 0.35)) continue;
      world::RobotSpec r = pioneer;
      r.description.name = "r" + std::to_string(w->robots.size());
      r.start = {x, y, 45 * std::numbers::pi / 180};
      w->robots.push_back(r);
    }
  if (static_cast<int>(w->robots.size()) < robots) std::abort();
  w->threads = g_threads;
  w->max_lanes = g_lanes;
  return *w;
}

// Stage's "wander" in short: ahead when the way is clear, else turn toward the freer
// side; after a collision, a step each of backing off, turning either way and going
// ahead until one of them is free. Robots keep moving, as they would in Stage.
robot::Velocity wander(const robot::SensorFrame& f) {
  const robot::RangeScan* laser = nullptr;
  for (const auto& s : f.scans)
    if (s.sensor == "laser") laser = &s;
  if (!laser) std::abort();
  if (f.stalled) {
    static const robot::Velocity escapes[] = {{-0.2, 0}, {0, 0.8}, {0, -0.8}, {0.2, 0}};
    return escapes[std::lround(f.time * 10) % 4];
  }
  size_t n = laser->ranges.size();
  float ahead = static_cast<float>(laser->range_max), right = 0, left = 0;
  for (size_t k = 0; k < n; ++k) {
    float r = laser->ranges[k];
    if (k > n / 3 && k < 2 * n / 3) ahead = std::min(ahead, r);
    (k < n / 2 ? right : left) += r;
  }
  if (ahead < 0.7f) return {0, left > right ? 0.6 : -0.6};
  return {0.3, 0};
}

// One step: every robot senses (laser and sonars) and wanders, then the world steps. The
// frame is kept from robot to robot and step to step, as a playback keeps its own
// (Robot::sense_into: its scans' storage reused).
void sense_and_step(world::Simulator& sim, robot::SensorFrame& frame) {
  for (size_t i = 0; i < sim.robot_count(); ++i) {
    robot::Robot& r = sim.robot(i);
    r.sense_into(frame);
    r.act(wander(frame));
  }
  sim.step();
}

// One step with the commands unchanged: every robot senses, then the world steps.
void sense_only_and_step(world::Simulator& sim, robot::SensorFrame& frame) {
  for (size_t i = 0; i < sim.robot_count(); ++i) {
    sim.robot(i).sense_into(frame);
    benchmark::DoNotOptimize(frame);
  }
  sim.step();
}

// How the robots drive: wandering (they keep moving), or each on the arc it was first
// sent on (0.3 m/s, 0.2 rad/s), as this benchmark had them before Dec 15 2026: most
// then end against a wall, stalled, and only their sensing is left to time.
enum class Driving { Wander, Arcs };

void run_steps(benchmark::State& state, int robots, Driving driving) {
  world::Simulator sim(cave(robots), 1);
  for (size_t i = 0; i < sim.robot_count(); ++i) sim.robot(i).act({0.3, 0.2});
  uint64_t steps = 0;
  robot::SensorFrame frame;
  for (auto _ : state) {
    if (driving == Driving::Wander) sense_and_step(sim, frame);
    else sense_only_and_step(sim, frame);
    ++steps;
  }
  double sim_seconds = static_cast<double>(steps) * sim.world().step;
  state.counters["x_real_time"] = benchmark::Counter(sim_seconds, benchmark::Counter::kIsRate);
}

void BM_CaveOneRobot(benchmark::State& state) { run_steps(state, 1, Driving::Wander); }
void BM_CaveHundredRobots(benchmark::State& state) { run_steps(state, 100, Driving::Wander); }
void BM_CaveOneRobotOnArcs(benchmark::State& state) { run_steps(state, 1, Driving::Arcs); }
void BM_CaveHundredRobotsOnArcs(benchmark::State& state) { run_steps(state, 100, Driving::Arcs); }

// Wall time (the rates too), since sensing may run on several threads; the CPU column is
// the whole process's, every thread's. On a shared machine wall time rises with other
// jobs: read the load beside it (x_real_time * Time / CPU is the rate per CPU second).
BENCHMARK(BM_CaveOneRobot)->Repetitions(5)->ReportAggregatesOnly(true)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_CaveHundredRobots)->Repetitions(5)->ReportAggregatesOnly(true)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_CaveOneRobotOnArcs)->Repetitions(5)->ReportAggregatesOnly(true)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK(BM_CaveHundredRobotsOnArcs)->Repetitions(5)->ReportAggregatesOnly(true)->MeasureProcessCPUTime()->UseRealTime();

// The cave with `robots` robots driving for a simulated minute; the peak memory of the
// whole process (loading the world included), from getrusage.
int report_peak_memory(int robots) {
  world::Simulator sim(cave(robots), 1);
  robot::SensorFrame frame;
  for (int step = 0; step < 600; ++step) sense_and_step(sim, frame);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("cave, %d robot(s), 600 steps: max RSS %.1f MB\n", robots, static_cast<double>(usage.ru_maxrss) * 1024 / 1e6);
  return 0;
}

double cpu_seconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

// A digest of every frame (each range's float bits, poses, bumpers) of `robots` robots
// wandering for `steps` steps: to check that a faster simulator senses exactly the same.
// Also the CPU seconds of the steps, the main thread's and all threads': on a loaded
// machine, the main thread's is what a step would take with a free core for each thread.
int report_digest(int robots, int steps) {
  world::Simulator sim(cave(robots), 1);
  double main_cpu = cpu_seconds(CLOCK_THREAD_CPUTIME_ID), all_cpu = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
  uint64_t h = 1469598103934665603u;  // FNV-1a over 64-bit words
  auto mix = [&h](uint64_t v) { h = (h ^ v) * 1099511628211u; };
  auto mix_double = [&](double v) { mix(std::bit_cast<uint64_t>(v)); };
  robot::SensorFrame f;
  for (int step = 0; step < steps; ++step)
    for (size_t i = 0; i < sim.robot_count(); ++i) {
      robot::Robot& r = sim.robot(i);
      r.sense_into(f);
      for (const auto& scan : f.scans)
        for (float range : scan.ranges) mix(std::bit_cast<uint32_t>(range));
      for (const auto& d : f.fiducials) mix(static_cast<uint64_t>(d.id)), mix_double(d.range), mix_double(d.bearing);
      mix_double(f.odometry.x), mix_double(f.odometry.y), mix_double(f.odometry.yaw);
      mix(f.bumpers.front | f.bumpers.back << 1 | f.bumpers.left << 2 | f.bumpers.right << 3 | f.stalled << 4);
      r.act(wander(f));
      if (i + 1 == sim.robot_count()) sim.step();
    }
  main_cpu = cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - main_cpu, all_cpu = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - all_cpu;
  for (size_t i = 0; i < sim.robot_count(); ++i)
    mix_double(sim.true_pose(i).x), mix_double(sim.true_pose(i).y), mix_double(sim.true_pose(i).yaw);
  std::fprintf(stderr, "CPU a step: main thread %.3f ms, all threads %.3f ms\n", main_cpu * 1e3 / std::max(steps, 1),
               all_cpu * 1e3 / std::max(steps, 1));
  std::printf("cave, %d robot(s), %d steps, %u thread(s): digest %016llx, %zu collisions\n", robots, steps,
              sim.threads(), static_cast<unsigned long long>(h), sim.collisions().size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strncmp(argv[1], "--threads=", 10) == 0) {
    g_threads = static_cast<unsigned>(std::max(1, std::atoi(argv[1] + 10)));
    argv[1] = argv[0], ++argv, --argc;  // the rest as if it had not been given
  }
  if (argc >= 2 && std::strncmp(argv[1], "--lanes=", 8) == 0) {
    g_lanes = static_cast<unsigned>(std::max(1, std::atoi(argv[1] + 8)));
    argv[1] = argv[0], ++argv, --argc;
  }
  if (argc == 2 && std::strncmp(argv[1], "--memory=", 9) == 0) return report_peak_memory(std::atoi(argv[1] + 9));
  if (argc == 3 && std::strncmp(argv[1], "--digest=", 9) == 0)
    return report_digest(std::atoi(argv[1] + 9), std::atoi(argv[2]));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
