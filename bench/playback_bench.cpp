// Benchmark of playback: brave patrolling (examples/t04) for 300 s of robot time in the
// example hall, with sensing (laser, fiducials), the predicate models, planning and path
// following; the intruder carries no fiducial, so the robot patrols all the while.
// Target (issue 5): at most 0.5 s of wall time.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "spbd/perception/world_objects.h"
#include "spbd/runtime/playback.h"
#include "spbd/world/loader.h"
#include "spbd/world/simulator.h"

namespace fs = std::filesystem;
using namespace spbd;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void BM_BravePatrolling300s(benchmark::State& state) {
  fs::path root(SPBD_SOURCE_DIR);
  program::CheckResult checked = program::check_text(read(root / "examples" / "t04_brave_patrolling.task"));
  world::WorldDiagnostics ds;
  auto hall = world::load_world((root / "examples" / "worlds" / "patrol.world").string(), {}, ds);
  if (!checked.ok() || !hall) return state.SkipWithError("cannot read the example");
  for (auto& o : hall->objects)
    if (o.name == "intruder") o.fiducial_return = 0;
  auto created = perception::Perception::create();
  world::OccupancyGrid map = world::map_of(*hall);
  double robot_time = 0;
  for (auto _ : state) {
    world::Simulator sim(*hall, 1);
    runtime::PlaybackOptions options;
    options.max_time = 300;
    options.map = &map;
    options.objects = perception::objects_of(sim.world());
    runtime::Playback playback(checked.program, *created.perception, sim.robot(0), options);
    playback.begin("brave_patrolling");
    robot_time = playback.run().time;
  }
  state.counters["robot_seconds"] = robot_time;
}

}  // namespace

BENCHMARK(BM_BravePatrolling300s)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK_MAIN();
