// Benchmarks of perception: evaluating every standard predicate on one frame (a 180-beam
// laser scan and 5 fiducials), through the native twins and through Lua alone, and
// creating the Lua state with the standard models loaded.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "spbd/perception/perception.h"

using namespace spbd;
using namespace spbd::perception;

namespace {

double deg(double d) { return d * std::numbers::pi / 180; }

const robot::RobotDescription& pioneer() {
  static const robot::RobotDescription r = [] {
    robot::RobotDescription d;
    d.footprint = {{0.2275, 0.1905}, {-0.2275, 0.1905}, {-0.2275, -0.1905}, {0.2275, -0.1905}};
    d.radius = std::hypot(0.2275, 0.1905);
    return d;
  }();
  return r;
}

// A frame in a corridor: walls 1 m to each side, 3 m ahead; five fiducials in view.
robot::SensorFrame corridor_frame() {
  robot::SensorFrame f;
  f.time = 12.3;
  f.odometry = {1.0, 0.5, deg(10)};
  f.true_pose = robot::Pose2D{1.02, 0.49, deg(11)};
  robot::RangeScan laser;
  laser.sensor = "laser";
  laser.mount = {0.03, 0, 0};
  laser.angle_min = -std::numbers::pi / 2;
  laser.angle_increment = std::numbers::pi / 179;
  laser.range_max = 8;
  for (int i = 0; i < 180; ++i) {
    double a = laser.angle_min + i * laser.angle_increment;
    double to_side = std::abs(std::sin(a)) > 1e-9 ? 1.0 / std::abs(std::sin(a)) : 8;
    double ahead = std::cos(a) > 1e-9 ? 3.0 / std::cos(a) : 8;
    laser.ranges.push_back(static_cast<float>(std::min({to_side, ahead, 8.0})));
  }
  f.scans.push_back(laser);
  f.fiducials = {{7, 2.0, deg(20)}, {3, 0.8, deg(2)}, {12, 4.0, deg(-30)}, {0, 6.0, deg(5)}, {5, 1.5, deg(-8)}};
  return f;
}

Context corridor_context() {
  Context c;
  c.robot = &pioneer();
  c.objects = {{"intruder", 7, std::nullopt}, {"target", 3, std::nullopt}, {"door", 0, robot::Point2D{2, 1}}};
  c.origin.begin({0, 0.5, 0});
  c.origin.follow({1.02, 0.49, deg(11)});
  return c;
}

// One atom of every standard predicate, as a task's guards would test them.
std::vector<Atom> guards() {
  auto w = [](const char* s) { return Arg::of(std::string(s)); };
  return {{"at", {Arg::of(1.0), Arg::of(0.5)}},          {"orientation", {Arg::of(deg(10))}},
          {"movedBy", {Arg::of(1.0)}},                    {"turnedBy", {Arg::of(deg(90))}},
          {"objectSpotted", {w("intruder"), w("center")}}, {"adjacent", {w("front")}},
          {"near", {w("robot"), Arg::any()}},             {"clear", {w("front")}},
          {"obstacle", {w("left"), w("near")}}};
}

Perception make(bool native) {
  Options o;
  o.native = native;
  auto created = Perception::create(o);
  if (!created.perception) {
    std::fprintf(stderr, "%s\n", created.errors.at(0).text().c_str());
    std::abort();
  }
  return std::move(*created.perception);
}

// look() at a new frame, then test one atom of each predicate: a tick's guard checks.
void BM_TestEveryPredicate(benchmark::State& state) {
  Perception p = make(state.range(0) != 0);
  robot::SensorFrame f = corridor_frame();
  Context c = corridor_context();
  std::vector<Atom> atoms = guards();
  size_t held = 0;
  for (auto _ : state) {
    p.look(f, c);
    for (const Atom& a : atoms) held += p.test(a).holds;
  }
  benchmark::DoNotOptimize(held);
  state.SetLabel(state.range(0) ? "native" : "lua");
}

// look() at a new frame, then observe everything that holds: what recording does.
void BM_ObserveEverything(benchmark::State& state) {
  Perception p = make(state.range(0) != 0);
  robot::SensorFrame f = corridor_frame();
  Context c = corridor_context();
  size_t atoms = 0;
  for (auto _ : state) {
    p.look(f, c);
    atoms = p.observe().atoms.size();
  }
  state.counters["atoms"] = static_cast<double>(atoms);
  state.SetLabel(state.range(0) ? "native" : "lua");
}

void BM_CreateWithStandardModels(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(make(false));
}

}  // namespace

BENCHMARK(BM_TestEveryPredicate)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK(BM_ObserveEverything)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK(BM_CreateWithStandardModels)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK_MAIN();
