// Planning in the example hall (examples/worlds/patrol.world, its walls drawn on the
// planner's map): building the planner's map, and plans of three kinds of goal. And a
// goto across the cave of Stage's simple.world, against the shortest path on the grid.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <queue>
#include <vector>

#include "control/free_space.h"
#include "control/test_worlds.h"
#include "spbd/control/planner.h"
#include "spbd/world/loader.h"
#include "spbd/world/world.h"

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
const spbd::control::Footprint kPioneerDisc = spbd::control::Footprint::disc(kPioneer);

// The clearance field of the whole hall (810 x 560 cells of 2 cm).
void BM_PlannerMap(benchmark::State& state) {
  for (auto _ : state) {
    Planner planner(hall_map(), kPioneerDisc);
    benchmark::DoNotOptimize(planner.clearance({0, 0}));
  }
}
BENCHMARK(BM_PlannerMap)->Unit(benchmark::kMillisecond)->Repetitions(7)->ReportAggregatesOnly(true);

// A goal across the hall on a free straight line: the fast check alone.
void BM_PlanStraight(benchmark::State& state) {
  Planner planner(hall_map(), kPioneerDisc);
  for (auto _ : state) benchmark::DoNotOptimize(planner.plan({0, 0}, {10, 0.5}));
}
BENCHMARK(BM_PlanStraight)->Unit(benchmark::kMillisecond)->Repetitions(7)->ReportAggregatesOnly(true);

// A goal behind the pillar: the flood fill, RRTConnect and the simplifier.
void BM_PlanAroundPillar(benchmark::State& state) {
  Planner planner(hall_map(), kPioneerDisc);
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
  Planner planner(hall_map(), kPioneerDisc);
  for (auto _ : state) {
    Plan plan = planner.plan({0, 0}, {7, 3});
    if (!plan.found()) state.SkipWithError(plan.reason.c_str());
    benchmark::DoNotOptimize(plan);
  }
}
BENCHMARK(BM_PlanAcrossTheHall)->Unit(benchmark::kMillisecond)->Repetitions(7)->ReportAggregatesOnly(true);

// ---- Across the cave of Stage's simple.world ----

// The cave's map for planning, as goto plans on it.
const spbd::world::OccupancyGrid& cave_map() {
  static const spbd::world::OccupancyGrid map = [] {
    std::filesystem::path simple = std::filesystem::path(SPBD_SOURCE_DIR) / ".." / "shared" / "stage-worlds" / "simple.world";
    spbd::world::WorldDiagnostics ds;
    auto w = spbd::world::load_world(simple.string(), {}, ds);
    if (!w) {
      std::fprintf(stderr, "cannot load %s:\n%s", simple.c_str(), ds.render().c_str());
      std::abort();
    }
    return spbd::world::map_of(*w);
  }();
  return map;
}

// The shortest way on the grid for the robot's centre, over the cells whose clearance
// (Planner::clearance at the cell's centre) is at least planner.inflation(): the start
// and goal (cell centres, far apart), and two lengths between them, 8-connected Dijkstra
// (which overestimates the true shortest path by up to ~8%) and Theta* (any-angle: a
// parent is kept while the straight line to it stays on such cells).
struct CaveQuery {
  Point2D from, to;
  double dijkstra8 = 0;  // metres
  double theta_star = 0; // metres
};

const CaveQuery& cave_query(const Planner& planner) {
  static const CaveQuery query = [&] {
    const spbd::world::OccupancyGrid& g = planner.map();
    const int w = g.width(), h = g.height();
    const double res = g.resolution();
    auto centre = [&](int cx, int cy) { return Point2D{g.origin_x() + (cx + 0.5) * res, g.origin_y() + (cy + 0.5) * res}; };
    std::vector<char> passable(static_cast<size_t>(w) * static_cast<size_t>(h));
    for (int cy = 0; cy < h; ++cy)
      for (int cx = 0; cx < w; ++cx)
        passable[static_cast<size_t>(cy) * static_cast<size_t>(w) + static_cast<size_t>(cx)] = planner.clearance(centre(cx, cy)) >= planner.inflation();
    auto idx = [&](int cx, int cy) { return static_cast<size_t>(cy) * static_cast<size_t>(w) + static_cast<size_t>(cx); };
    auto is_free = [&](int cx, int cy) { return cx >= 0 && cy >= 0 && cx < w && cy < h && passable[idx(cx, cy)]; };
    // The cell nearest (x, y) of those passing `ok`.
    auto nearest = [&](double x, double y, auto ok) {
      int best = -1;
      double best_d = std::numeric_limits<double>::infinity();
      for (int cy = 0; cy < h; ++cy)
        for (int cx = 0; cx < w; ++cx) {
          if (!ok(cx, cy)) continue;
          Point2D c = centre(cx, cy);
          double d = std::hypot(c.x - x, c.y - y);
          if (d < best_d) best_d = d, best = static_cast<int>(idx(cx, cy));
        }
      return best;
    };
    const double x0 = g.origin_x(), y0 = g.origin_y(), x1 = x0 + w * res, y1 = y0 + h * res;
    // The start: near the lower-left corner, with clearance to spare.
    int start = nearest(x0, y0, [&](int cx, int cy) { return planner.clearance(centre(cx, cy)) > planner.inflation() + 0.05; });
    if (start < 0) std::abort();

    // 8-connected Dijkstra from the start over the free cells: every distance.
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> dist(passable.size(), inf);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    dist[static_cast<size_t>(start)] = 0, open.push({0, start});
    while (!open.empty()) {
      auto [d, i] = open.top();
      open.pop();
      if (d > dist[static_cast<size_t>(i)]) continue;
      int cx = i % w, cy = i / w;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx == 0 && dy == 0) || !is_free(cx + dx, cy + dy)) continue;
          double nd = d + res * ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
          size_t j = idx(cx + dx, cy + dy);
          if (nd < dist[j]) dist[j] = nd, open.push({nd, static_cast<int>(j)});
        }
    }
    // The goal: of the cells reached from the start, with clearance to spare, the one
    // nearest the upper-right corner.
    int goal = nearest(x1, y1, [&](int cx, int cy) {
      return dist[idx(cx, cy)] < inf && planner.clearance(centre(cx, cy)) > planner.inflation() + 0.05;
    });
    if (goal < 0) std::abort();

    // Theta*, start to goal. Line of sight: the segment between cell centres, sampled
    // every quarter cell, stays on free cells.
    auto sight = [&](int a, int b) {
      Point2D pa = centre(a % w, a / w), pb = centre(b % w, b / w);
      double len = std::hypot(pb.x - pa.x, pb.y - pa.y);
      int n = static_cast<int>(std::ceil(len / (res / 4))) + 1;
      for (int k = 0; k <= n; ++k) {
        double t = static_cast<double>(k) / n;
        if (!is_free(g.cell_x(pa.x + t * (pb.x - pa.x)), g.cell_y(pa.y + t * (pb.y - pa.y)))) return false;
      }
      return true;
    };
    auto euclid = [&](int a, int b) {
      Point2D pa = centre(a % w, a / w), pb = centre(b % w, b / w);
      return std::hypot(pb.x - pa.x, pb.y - pa.y);
    };
    std::vector<double> gs(passable.size(), inf);
    std::vector<int> parent(passable.size(), -1);
    std::vector<char> closed(passable.size(), 0);
    gs[static_cast<size_t>(start)] = 0, parent[static_cast<size_t>(start)] = start;
    while (!open.empty()) open.pop();
    open.push({euclid(start, goal), start});
    while (!open.empty()) {
      int s = open.top().second;
      open.pop();
      if (closed[static_cast<size_t>(s)]) continue;
      closed[static_cast<size_t>(s)] = 1;
      if (s == goal) break;
      int cx = s % w, cy = s / w;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx == 0 && dy == 0) || !is_free(cx + dx, cy + dy)) continue;
          int n = static_cast<int>(idx(cx + dx, cy + dy));
          if (closed[static_cast<size_t>(n)]) continue;
          int p = parent[static_cast<size_t>(s)];
          int via = sight(p, n) ? p : s;
          double ng = gs[static_cast<size_t>(via)] + euclid(via, n);
          if (ng < gs[static_cast<size_t>(n)]) {
            gs[static_cast<size_t>(n)] = ng, parent[static_cast<size_t>(n)] = via;
            open.push({ng + euclid(n, goal), n});
          }
        }
    }
    CaveQuery q;
    q.from = centre(start % w, start / w), q.to = centre(goal % w, goal / w);
    q.dijkstra8 = dist[static_cast<size_t>(goal)];
    q.theta_star = gs[static_cast<size_t>(goal)];
    std::printf("cave: %d x %d cells of %.3f m; from (%.3f, %.3f) (clearance %.3f) to (%.3f, %.3f) (clearance %.3f), inflation %.3f;"
                " shortest on the grid: Theta* %.3f m, 8-connected Dijkstra %.3f m\n",
                w, h, res, q.from.x, q.from.y, planner.clearance(q.from), q.to.x, q.to.y, planner.clearance(q.to),
                planner.inflation(), q.theta_star, q.dijkstra8);
    return q;
  }();
  return query;
}

// A goto from near the cave's lower-left corner to near its upper-right one: the path's
// length against the shortest on the grid (Theta*; the 8-connected Dijkstra too).
void BM_PlanAcrossTheCave(benchmark::State& state) {
  Planner planner(cave_map(), kPioneerDisc);
  const CaveQuery& q = cave_query(planner);
  Plan plan;
  for (auto _ : state) {
    plan = planner.plan({q.from.x, q.from.y}, q.to);
    if (!plan.found()) state.SkipWithError(plan.reason.c_str());
    benchmark::DoNotOptimize(plan);
  }
  state.counters["path_m"] = plan.length();
  state.counters["theta_star_m"] = q.theta_star;
  state.counters["dijkstra8_m"] = q.dijkstra8;
  state.counters["ratio"] = plan.length() / q.theta_star;
  state.counters["iterations"] = plan.iterations;
}
BENCHMARK(BM_PlanAcrossTheCave)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
