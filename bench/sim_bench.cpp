// Benchmarks of the simulator: one Pioneer (180-beam laser, fiducial finder) in Stage's
// cave (simple.world), and 100 of them, at 100 ms steps: times faster than real time.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <numbers>

#include "spbd/world/loader.h"
#include "spbd/world/simulator.h"

namespace fs = std::filesystem;
using namespace spbd;

namespace {

// The cave of Stage's simple.world, with one or `robots` Pioneer 3-DX robots in it.
world::World cave(int robots) {
  fs::path simple = fs::path(SPBD_SOURCE_DIR) / ".." / "shared" / "stage-worlds" / "simple.world";
  world::WorldDiagnostics ds;
  auto w = world::load_world(simple.string(), {}, ds);
  if (!w) {
    std::fprintf(stderr, "cannot load %s:\n%s", simple.c_str(), ds.render().c_str());
    std::abort();
  }
  w->robots.clear();
  for (int i = 0; i < robots; ++i) {
    world::RobotSpec r;
    r.description = world::pioneer3dx("r" + std::to_string(i));
    r.start = {-7 + 0.7 * (i % 20), -7 + 0.7 * (i / 20), 45 * std::numbers::pi / 180};
    w->robots.push_back(r);
  }
  return *w;
}

// Each step: every robot senses (laser and fiducials), commands a velocity, the world steps.
void run_steps(benchmark::State& state, int robots) {
  world::Simulator sim(cave(robots), 1);
  for (size_t i = 0; i < sim.robot_count(); ++i) sim.robot(i).act({0.3, 0.2});
  uint64_t steps = 0;
  for (auto _ : state) {
    for (size_t i = 0; i < sim.robot_count(); ++i) benchmark::DoNotOptimize(sim.robot(i).sense());
    sim.step();
    ++steps;
  }
  double sim_seconds = static_cast<double>(steps) * sim.world().step;
  state.counters["x_real_time"] = benchmark::Counter(sim_seconds, benchmark::Counter::kIsRate);
}

void BM_CaveOneRobot(benchmark::State& state) { run_steps(state, 1); }
void BM_CaveHundredRobots(benchmark::State& state) { run_steps(state, 100); }

BENCHMARK(BM_CaveOneRobot)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_CaveHundredRobots)->Repetitions(5)->ReportAggregatesOnly(true)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
