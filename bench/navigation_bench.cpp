// Navigation where the robot fits (issue 21): a corpus of gotos in Stage's model of the
// UoA robotics lab (with its tables) and in everything.world's hospital, each planned
// and then followed on the simulator, side by side: by the planner as it is (the
// footprint where the disc does not fit, its lattice first), by the footprint's OMPL
// searches alone (no lattice), and by the disc alone (the planner before the footprint).
// Only pairs that the exhaustive lattice search (control/lattice_search.h) can join count. Two bands of goal: 0.22-0.40 m from the nearest obstacle, and farther.
//
//   spbd_bench_navigation [--pairs N] [--world uoa|hospital|all] [--seed S] [--verbose]
//                         [--corpus PREFIX] [--plan-only [--repeat N]]
//
// --corpus keeps each world's corpus in PREFIX.WORLD.PAIRS.SEED and reads it from there
// the next time; --plan-only plans without following (each query N times), for profiling.
//
// Prints, per world, band and planner: reached (followed to within 0.10 m, no
// collision), collisions, planning time p50 and p99, and the path's length against the
// lattice's shortest (median and worst).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "control/geometry.h"
#include "control/lattice_search.h"
#include "control/pose_space.h"
#include "control/testing.h"
#include "spbd/control/controller.h"
#include "spbd/control/planner.h"
#include "spbd/world/loader.h"
#include "spbd/world/simulator.h"
#include "spbd/world/world.h"

namespace {

using namespace spbd;
using control::Point2D;
using control::Pose2D;

struct Query {
  Pose2D start;
  Point2D goal;
  double shortest;  // metres, the lattice's way
  bool tight;       // the goal is 0.22-0.40 m from the nearest obstacle
};

struct Outcome {
  bool planned = false, reached = false, collided = false;
  double plan_ms = 0, ratio = 0;
  std::string reason;
};

world::World load(const std::string& name) {
  std::filesystem::path dir = std::filesystem::path(SPBD_SOURCE_DIR) / "../shared/stage-worlds";
  world::WorldDiagnostics diagnostics;
  auto w = world::load_world((dir / (name + ".world")).string(), {}, diagnostics);
  if (!w) std::fprintf(stderr, "%s\n", diagnostics.render().c_str()), std::exit(1);
  return std::move(*w);
}

// Random pairs the lattice joins, `pairs` per band, from a seeded generator.
std::vector<Query> corpus(const control::ClearanceMap& map, const control::PoseSpace& space, int pairs, unsigned seed) {
  control::testing::Lattice lattice(space, 0.04);
  std::mt19937 rng(seed);
  std::vector<Query> out;
  int tight = 0, open = 0;
  for (int attempt = 0; attempt < 400 && (tight < pairs || open < pairs); ++attempt) {
    int x = static_cast<int>(rng() % static_cast<unsigned>(lattice.nx())), y = static_cast<int>(rng() % static_cast<unsigned>(lattice.ny()));
    int k = static_cast<int>(rng() % 8);
    if (!lattice.fits(x, y, k)) continue;
    std::vector<double> d = lattice.distances_from(x, y, k);
    std::vector<size_t> reachable[2];
    for (size_t i = 0; i < d.size(); ++i) {
      if (!std::isfinite(d[i]) || d[i] < 1.0) continue;
      Point2D p = lattice.point(static_cast<int>(i % static_cast<size_t>(lattice.nx())), static_cast<int>(i / static_cast<size_t>(lattice.nx())));
      double c = map.clearance(p);
      if (c >= 0.22) reachable[c < 0.40 ? 0 : 1].push_back(i);
    }
    for (int band = 0; band < 2; ++band) {
      int& have = band == 0 ? tight : open;
      for (int n = 0; n < 2 && have < pairs && !reachable[band].empty(); ++n, ++have) {
        size_t i = reachable[band][rng() % reachable[band].size()];
        Point2D goal = lattice.point(static_cast<int>(i % static_cast<size_t>(lattice.nx())), static_cast<int>(i / static_cast<size_t>(lattice.nx())));
        out.push_back({lattice.pose(x, y, k), goal, d[i], band == 0});
      }
    }
  }
  return out;
}

// Plans the query, then (when asked) follows the plan on the simulator for at most 120 s,
// or four times as long as the plan takes at top speed.
Outcome run(const world::World& world, const control::Planner& planner, const Query& q, bool follow) {
  Outcome o;
  auto t0 = std::chrono::steady_clock::now();
  control::Plan plan = planner.plan(q.start, q.goal);
  o.plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  o.planned = plan.found();
  o.reason = plan.reason;
  if (!o.planned) return o;
  o.ratio = plan.length() / q.shortest;
  if (!follow) return o;
  world::World w = world;
  w.robots.resize(1);  // alone, with nothing moving: the corpus measures planning and following
  std::erase_if(w.objects, [](const world::WorldObject& object) { return object.motion.has_value(); });
  w.robots.at(0).start = q.start;
  w.robots.at(0).odometry_error = {0, 0, 0};
  world::Simulator sim(std::move(w), 1);
  control::GotoController go(planner, q.goal, sim.robot(0).description().limits);
  // Long enough for the longest ways across the hospital, slowed near obstacles.
  double limit = std::max(120.0, 4 * plan.length() / sim.robot(0).description().limits.max_linear);
  control::testing::Run followed = control::testing::drive(sim, go, limit);
  o.collided = followed.collided;
  o.reached = followed.status == control::Status::Done && !o.collided;
  if (followed.status == control::Status::Failed) o.reason = followed.reason;
  return o;
}

// The corpus from `path` when it is there (written by an earlier run with the same world,
// pairs and seed: the exhaustive search takes minutes), else drawn and written there.
std::vector<Query> cached_corpus(const std::string& path, const control::ClearanceMap& map, const control::PoseSpace& space,
                                 int pairs, unsigned seed) {
  std::vector<Query> out;
  if (FILE* f = path.empty() ? nullptr : std::fopen(path.c_str(), "r")) {
    Query q;
    int tight = 0;
    while (std::fscanf(f, "%lf %lf %lf %lf %lf %lf %d", &q.start.x, &q.start.y, &q.start.yaw, &q.goal.x, &q.goal.y, &q.shortest,
                       &tight) == 7)
      q.tight = tight != 0, out.push_back(q);
    std::fclose(f);
    return out;
  }
  out = corpus(map, space, pairs, seed);
  if (FILE* f = path.empty() ? nullptr : std::fopen(path.c_str(), "w")) {
    for (const Query& q : out)
      std::fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g %d\n", q.start.x, q.start.y, q.start.yaw, q.goal.x, q.goal.y, q.shortest,
                   q.tight ? 1 : 0);
    std::fclose(f);
  }
  return out;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::min<double>(static_cast<double>(v.size()) - 1, std::floor(p * static_cast<double>(v.size()))))];
}

void report(const char* world, const char* band, const char* planner, const std::vector<Outcome>& outcomes) {
  int reached = 0, collided = 0;
  std::vector<double> ms, ratio;
  for (const Outcome& o : outcomes) {
    reached += o.reached, collided += o.collided;
    ms.push_back(o.plan_ms);
    if (o.planned) ratio.push_back(o.ratio);
  }
  std::printf("| %s | %s | %s | %d/%zu | %d | %.1f | %.1f | %.3f | %.3f |\n", world, band, planner, reached, outcomes.size(),
              collided, percentile(ms, 0.5), percentile(ms, 0.99), percentile(ratio, 0.5), percentile(ratio, 1.0));
}

}  // namespace

int main(int argc, char** argv) {
  int pairs = 100, repeat = 1;
  unsigned seed = 7;
  std::string which = "all", cache;
  bool verbose = false, plan_only = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--pairs") && i + 1 < argc) pairs = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seed = static_cast<unsigned>(std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--world") && i + 1 < argc) which = argv[++i];
    else if (!std::strcmp(argv[i], "--verbose")) verbose = true;
    else if (!std::strcmp(argv[i], "--corpus") && i + 1 < argc) cache = argv[++i];
    else if (!std::strcmp(argv[i], "--plan-only")) plan_only = true;
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else return std::fprintf(stderr, "usage: %s [--pairs N] [--world uoa|hospital|all] [--seed S] [--verbose] [--corpus PREFIX] [--plan-only [--repeat N]]\n", argv[0]), 2;
  }
  std::printf("| world | goals | planner | reached | collisions | plan p50 ms | plan p99 ms | length p50 | length max |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const char* name : {"uoa", "hospital"}) {
    if (which != "all" && which != name) continue;
    world::World w = load(std::string(name) == "uoa" ? "uoa_robotics_lab" : "everything");
    world::OccupancyGrid map = world::map_of(w);
    control::Footprint footprint = control::Footprint::of(w.robots.at(0).description);
    control::ClearanceMap clearance(map);
    control::PoseSpace space(clearance, footprint, control::PlannerOptions{}.footprint_margin);
    std::string cached = cache.empty() ? "" : cache + "." + name + "." + std::to_string(pairs) + "." + std::to_string(seed);
    std::vector<Query> queries = cached_corpus(cached, clearance, space, pairs, seed);
    control::Planner with_footprint(map, footprint), ompl_alone(map, footprint, {.lattice = false}),
        disc_alone(map, footprint, {.footprint = false});
    for (int band = 0; band < 2; ++band) {
      std::vector<Outcome> now, ompl, before;
      for (const Query& q : queries) {
        if (q.tight != (band == 0)) continue;
        now.push_back(run(w, with_footprint, q, !plan_only));
        if (plan_only) {
          for (int again = 1; again < repeat; ++again) now.push_back(run(w, with_footprint, q, false));
          continue;
        }
        ompl.push_back(run(w, ompl_alone, q, true));
        before.push_back(run(w, disc_alone, q, true));
        if (verbose && !now.back().reached)
          std::fprintf(stderr, "%s: (%.2f, %.2f, %.0f) -> (%.2f, %.2f): %s%s\n", name, q.start.x, q.start.y, q.start.yaw * 180 / M_PI,
                       q.goal.x, q.goal.y, now.back().reason.c_str(), now.back().collided ? " (collided)" : "");
      }
      const char* label = band == 0 ? "0.22-0.40 m" : "over 0.40 m";
      report(name, label, "footprint", now);
      if (plan_only) continue;
      report(name, label, "footprint, OMPL alone", ompl);
      report(name, label, "disc alone", before);
    }
  }
}
