// Benchmarks of playback. The interpreter's own cost per tick on a deep generated
// program (target, issue 5: at most 50 ns per active node). Brave patrolling
// (examples/t04) for 300 s of robot time in the example hall, with sensing (laser,
// fiducials), the predicate models, planning and path following; the intruder carries
// no fiducial, so the robot patrols all the while (target: at most 0.5 s of wall time).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "spbd/perception/world_objects.h"
#include "spbd/runtime/playback.h"
#include "spbd/session/backend.h"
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
  double robot_time = 0;
  for (auto _ : state) {
    std::unique_ptr<session::Backend> sim = session::simulated_backend(*hall, 1);
    runtime::PlaybackOptions options;
    options.max_time = 300;
    options.map = sim->map();
    options.objects = sim->objects();
    runtime::Playback playback(checked.program, *created.perception, sim->robot(), options);
    playback.begin("brave_patrolling");
    robot_time = playback.run().time;
  }
  state.counters["robot_seconds"] = robot_time;
}

// A robot whose sensing costs nothing: the same frame every tick, only the time moving.
class StillRobot : public robot::Robot {
 public:
  StillRobot() {
    description_.footprint = {{0.25, 0.2}, {-0.25, 0.2}, {-0.25, -0.2}, {0.25, -0.2}};
    description_.radius = 0.32;
    frame_.true_pose = robot::Pose2D{1, 1, 0};
    frame_.odometry = {1, 1, 0};
  }
  const robot::RobotDescription& description() const override { return description_; }
  robot::SensorFrame sense() override { return frame_; }
  void act(robot::Velocity) override {}
  void wait(double seconds) override { frame_.time += seconds; }

 private:
  robot::RobotDescription description_;
  robot::SensorFrame frame_;
};

// A generated program: a chain of `depth` tasks, each calling the next and watched by two
// break conditions that do not hold (three atoms); the last holds the robot in a motor
// state whose guard does not hold. About ten program nodes a task.
std::string chain(int depth) {
  std::string text;
  for (int k = 0; k < depth; ++k) {
    text += "task t" + std::to_string(k) + " {\n";
    text += k + 1 < depth ? "  t" + std::to_string(k + 1) + "\n" : "  forward until movedBy(1000)\n";
    text += "  break when adjacent(back)\n  break when at(9, 9) and orientation(180)\n}\n";
  }
  return text;
}

// One tick of a deep program: every frame's breaks tested (natively), then the leaf's
// guard. Reported per active node: the frames plus the atoms tested.
// Range 1: 1 native models, 0 the Lua models alone.
void BM_TickOverhead(benchmark::State& state) {
  int depth = static_cast<int>(state.range(0));
  program::CheckResult checked = program::check_text(chain(depth));
  if (!checked.ok()) return state.SkipWithError("the generated program does not check");
  perception::Options models;
  models.native = state.range(1) != 0;
  auto created = perception::Perception::create(models);
  StillRobot robot;
  runtime::Playback playback(checked.program, *created.perception, robot);
  playback.begin("t0");
  playback.tick();
  for (auto _ : state) playback.tick();
  double active = depth + 3.0 * depth + 1;  // frames, atoms of the breaks, the leaf's atom
  state.counters["active_nodes"] = active;
  state.counters["ns_per_active_node"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * active, benchmark::Counter::kIsRate |
                                                                           benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_TickOverhead)->Args({100, 1})->Args({100, 0})->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK(BM_BravePatrolling300s)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK_MAIN();
