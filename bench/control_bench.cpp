// Planning in the example hall (examples/worlds/patrol.world, its walls drawn on the
// planner's map): building the planner's map, and plans of three kinds of goal.
#include <benchmark/benchmark.h>

#include "control/free_space.h"
#include "control/test_worlds.h"
#include "spbd/control/planner.h"

namespace {

using spbd::control::Plan;
using spbd::control::Planner;
using spbd::control::Point2D;
namespace testing = spbd::control::testing;

const spbd::world::OccupancyGrid& hall_map() {
  static const spbd::world::OccupancyGrid map = testing::static_map(testing::patrol_world());
  return map;
}

constexpr double kPioneer = 0.329;

// The clearance field of the whole hall (810 x 560 cells of 2 cm).
void BM_PlannerMap(benchmark::State& state) {
  for (auto _ : state) {
    Planner planner(hall_map(), kPioneer);
    benchmark::DoNotOptimize(planner.clearance({0, 0}));
  }
}
BENCHMARK(BM_PlannerMap)->Unit(benchmark::kMillisecond)->Repetitions(7)->ReportAggregatesOnly(true);

// A goal across the hall on a free straight line: the fast check alone.
void BM_PlanStraight(benchmark::State& state) {
  Planner planner(hall_map(), kPioneer);
  for (auto _ : state) benchmark::DoNotOptimize(planner.plan({0, 0}, {10, 0.5}));
}
BENCHMARK(BM_PlanStraight)->Unit(benchmark::kMillisecond)->Repetitions(7)->ReportAggregatesOnly(true);

// A goal behind the pillar: the flood fill, RRTConnect and the simplifier.
void BM_PlanAroundPillar(benchmark::State& state) {
  Planner planner(hall_map(), kPioneer);
  for (auto _ : state) {
    Plan plan = planner.plan({3, 2}, {7, 2});
    if (!plan.found() || plan.straight) state.SkipWithError("expected a search");
    benchmark::DoNotOptimize(plan);
  }
}
BENCHMARK(BM_PlanAroundPillar)->Unit(benchmark::kMillisecond)->Repetitions(7)->ReportAggregatesOnly(true);

// The flood fill alone, as plan() runs it before a search, (3, 2) to (7, 2): the part of
// BM_PlanAroundPillar that is not OMPL's.
void BM_FloodFill(benchmark::State& state) {
  spbd::control::ClearanceMap map(hall_map());
  spbd::control::FreeSpace space(map, kPioneer + spbd::control::PlannerOptions{}.margin);
  space.allow_near({3, 2}), space.allow_near({7, 2});
  for (auto _ : state) benchmark::DoNotOptimize(space.connected({3, 2}, {7, 2}));
}
BENCHMARK(BM_FloodFill)->Unit(benchmark::kMillisecond)->Repetitions(7)->ReportAggregatesOnly(true);

// From the start to the far corner past the pillar and the target.
void BM_PlanAcrossTheHall(benchmark::State& state) {
  Planner planner(hall_map(), kPioneer);
  for (auto _ : state) {
    Plan plan = planner.plan({0, 0}, {7, 3});
    if (!plan.found()) state.SkipWithError(plan.reason.c_str());
    benchmark::DoNotOptimize(plan);
  }
}
BENCHMARK(BM_PlanAcrossTheHall)->Unit(benchmark::kMillisecond)->Repetitions(7)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
