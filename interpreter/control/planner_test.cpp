// The planner on hand-built grids: straight segments, ways around walls, failures a user
// can act on, and paths that are the same bit for bit.
#include "spbd/control/planner.h"

#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cstring>
#include <random>

#include "control/free_space.h"
#include "control/testing.h"

namespace spbd::control {
namespace {

using testing::fill;
using testing::room;

constexpr double kPioneer = 0.329;  // the Pioneer 3-DX's radius
const Footprint kPioneerDisc = Footprint::disc(kPioneer);  // the disc the planner took it for

// A 10 m x 6 m room with a wall across it from the floor to 1 m short of the ceiling.
world::OccupancyGrid room_with_wall() {
  world::OccupancyGrid g = room(-5, -3, 10, 6);
  fill(g, -0.1, -3, 0.1, 2);
  return g;
}

// Every centimetre of the path keeps the planner's clearance, or, near the start or the
// goal, at least the clearance of that endpoint (the eased rule of free_space.h).
bool keeps_clear(const Planner& planner, const std::vector<Point2D>& path, double resolution) {
  Point2D from = path.front(), to = path.back();
  auto ok = [&](Point2D p) {
    double c = planner.clearance(p), near = planner.inflation() + resolution;
    return c >= planner.inflation() || (distance(p, from) <= near && c >= planner.clearance(from)) ||
           (distance(p, to) <= near && c >= planner.clearance(to));
  };
  for (size_t i = 1; i < path.size(); ++i)
    for (double t = 0; t <= 1; t += 0.01 / std::max(0.01, distance(path[i - 1], path[i])))
      if (!ok(lerp(path[i - 1], path[i], t))) return false;
  return ok(to);
}

// Every centimetre of a tight path's legs, the footprint at the leg's heading fits
// (turns at the corners are the planner's own tests').
bool footprint_fits_along(const Planner& planner, const std::vector<Point2D>& path) {
  for (size_t i = 1; i < path.size(); ++i) {
    double heading = std::atan2(path[i].y - path[i - 1].y, path[i].x - path[i - 1].x);
    for (double t = 0; t <= 1; t += 0.01 / std::max(0.01, distance(path[i - 1], path[i]))) {
      Point2D p = lerp(path[i - 1], path[i], t);
      if (!planner.fits({p.x, p.y, heading})) return false;
    }
  }
  return true;
}

void expect_path_is_free(const Planner& planner, const Plan& plan, Point2D from, Point2D to) {
  ASSERT_TRUE(plan.found()) << plan.reason;
  ASSERT_GE(plan.path.size(), 2u);
  EXPECT_EQ(plan.path.front().x, from.x);
  EXPECT_EQ(plan.path.front().y, from.y);
  EXPECT_EQ(plan.path.back().x, to.x);
  EXPECT_EQ(plan.path.back().y, to.y);
  if (plan.tight) EXPECT_TRUE(footprint_fits_along(planner, plan.path));
  else EXPECT_TRUE(keeps_clear(planner, plan.path, planner.map().resolution()));
}

bool same_bits(const std::vector<Point2D>& a, const std::vector<Point2D>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Point2D)) == 0;
}

TEST(Planner, TakesTheStraightSegmentWhenItIsFree) {
  Planner planner(room(-5, -3, 10, 6), kPioneerDisc);
  Plan plan = planner.plan({-3, 0}, {3, 1});
  expect_path_is_free(planner, plan, {-3, 0}, {3, 1});
  EXPECT_TRUE(plan.straight);
  EXPECT_EQ(plan.path.size(), 2u);
  EXPECT_EQ(plan.iterations, 0u);
}

TEST(Planner, PlansAroundAWall) {
  Planner planner(room_with_wall(), kPioneerDisc);
  Plan plan = planner.plan({-3, 0}, {3, 0});
  expect_path_is_free(planner, plan, {-3, 0}, {3, 0});
  EXPECT_FALSE(plan.straight);
  EXPECT_GT(plan.iterations, 0u);
  // Over the wall's end at y = 2: the way is at least the two legs up to the gap.
  double over = 2 * std::hypot(3.0, 2.0 + planner.inflation());
  EXPECT_GT(plan.length(), over - 0.05);
  EXPECT_LT(plan.length(), over * 1.15) << "the simplified path should be close to the shortest";
  double highest = -1e9;
  for (Point2D p : plan.path) highest = std::max(highest, p.y);
  EXPECT_GT(highest, 2.0);
}

// Five walls across a 10 m room, their gaps at alternate ends: the way from (-4, -4.3) to
// (4, 4.3) runs back and forth, about four times as long as the straight line.
world::OccupancyGrid serpentine() {
  world::OccupancyGrid g = room(-5, -5, 10, 10);
  for (int i = 0; i < 5; ++i) {
    double y = -3.3 + 1.65 * i;
    if (i % 2 == 0) fill(g, -5, y - 0.05, 3.8, y + 0.05);
    else fill(g, -3.8, y - 0.05, 5, y + 0.05);
  }
  return g;
}

TEST(Planner, FindsTheWayThroughASerpentine) {
  world::OccupancyGrid g = serpentine();
  Planner planner(g, kPioneerDisc);
  Plan plan = planner.plan({-4, -4.3}, {4, 4.3});
  expect_path_is_free(planner, plan, {-4, -4.3}, {4, 4.3});
  EXPECT_GT(plan.length(), 40.0);
  EXPECT_LT(plan.iterations, planner.options().max_iterations);
}

TEST(Planner, AnEnclosedGoalHasNoWayWithTheReason) {
  world::OccupancyGrid g = room(-5, -3, 10, 6);
  fill(g, 1, -1, 4, -0.9), fill(g, 1, 0.9, 4, 1), fill(g, 1, -1, 1.1, 1), fill(g, 3.9, -1, 4, 1);  // a closed box
  Planner planner(g, kPioneerDisc);
  Plan plan = planner.plan({-3, 0}, {2.5, 0});
  EXPECT_FALSE(plan.found());
  EXPECT_EQ(plan.error, PlanError::Enclosed);
  EXPECT_EQ(plan.reason, "no way to (2.50, 0.00) was found: it may be enclosed");
  EXPECT_TRUE(plan.path.empty());
}

TEST(Planner, AGapNarrowerThanTheRobotIsNoWay) {
  world::OccupancyGrid g = room(-5, -3, 10, 6);
  fill(g, -0.1, -3, 0.1, -0.25), fill(g, -0.1, 0.25, 0.1, 3);  // a door 0.5 m wide; the robot is 0.66 m across
  Planner planner(g, kPioneerDisc);
  Plan plan = planner.plan({-3, 0}, {3, 0});
  EXPECT_EQ(plan.error, PlanError::NotFound) << plan.reason;
  EXPECT_EQ(plan.reason, "no way to (3.00, 0.00) was found: the way is too narrow for the robot (0.66 m wide)");
  EXPECT_EQ(plan.iterations, 0u) << "known before any search";
}

TEST(Planner, AGoalInsideAWallIsRefused) {
  Planner planner(room_with_wall(), kPioneerDisc);
  Plan plan = planner.plan({-3, 0}, {0, 0});
  EXPECT_EQ(plan.error, PlanError::GoalBlocked);
  EXPECT_EQ(plan.reason, "the goal (0.00, 0.00) is inside a wall or too close to one: "
                         "the robot fits no nearer than (-0.47, -0.02), 0.48 m away");
  ASSERT_TRUE(plan.nearest);
  EXPECT_TRUE(planner.fits({plan.nearest->x, plan.nearest->y, 0}));
  plan = planner.plan({-3, 0}, {0.3, 0});  // beside the wall: the robot would not fit
  EXPECT_EQ(plan.error, PlanError::GoalBlocked);
}

TEST(Planner, AStartInsideAnObstacleIsRefused) {
  Planner planner(room_with_wall(), kPioneerDisc);
  Plan plan = planner.plan({0, 0}, {3, 0});
  EXPECT_EQ(plan.error, PlanError::StartInObstacle);
  EXPECT_EQ(plan.reason, "the robot's position (0.00, 0.00) is inside an obstacle");
}

TEST(Planner, PlacesOffTheMapAreRefused) {
  Planner planner(room_with_wall(), kPioneerDisc);
  EXPECT_EQ(planner.plan({-3, 0}, {12, 3}).reason, "the goal (12.00, 3.00) is outside the map");
  EXPECT_EQ(planner.plan({-9, 0}, {3, 0}).error, PlanError::StartOutsideMap);
  // A huge number typed by mistake is said in a few digits, not three hundred.
  EXPECT_EQ(planner.plan({-3, 0}, {1e308, 0}).reason, "the goal (1e+308, 0.00) is outside the map");
}

// A robot that stopped closer to a wall than the margin can still leave, and a goal
// closer to a wall than the margin (but with room for the robot) can be reached.
TEST(Planner, ARobotCloseToAWallCanLeaveAndAGoalCloseToOneCanBeReached) {
  Planner planner(room_with_wall(), kPioneerDisc);
  // Where, either side of the wall, the robot just fits: nearer than the margin asks.
  auto just_fits = [&](double from_x, double step) {
    Point2D p{from_x, -2};
    while (planner.clearance(p) < kPioneer + 0.01) p.x += step;
    return p;
  };
  Point2D start = just_fits(-0.1, -0.01), goal = just_fits(0.1, 0.01);
  ASSERT_LT(planner.clearance(start), planner.inflation());
  ASSERT_LT(planner.clearance(goal), planner.inflation());
  expect_path_is_free(planner, planner.plan({start.x, start.y}, goal), start, goal);
}

TEST(Planner, PlansAroundObstaclesAddedLater) {
  Planner planner(room(-5, -3, 10, 6), kPioneerDisc);
  ASSERT_TRUE(planner.plan({-3, 0}, {3, 0}).straight);
  Planner blocked = planner;  // the copy sees the new obstacle, the original does not
  std::vector<Point2D> box;
  for (double y = -0.5; y <= 0.5; y += 0.02) box.push_back({0, y});
  blocked.add_obstacles(box);
  Plan around = blocked.plan({-3, 0}, {3, 0});
  expect_path_is_free(blocked, around, {-3, 0}, {3, 0});
  EXPECT_FALSE(around.straight);
  EXPECT_TRUE(planner.plan({-3, 0}, {3, 0}).straight);
}

TEST(Planner, SamePlanBitForBitWhateverWasPlannedBefore) {
  Planner first(room_with_wall(), kPioneerDisc);
  Plan a = first.plan({-3, 0}, {3, 0});
  Planner other(room_with_wall(), kPioneerDisc, {.seed = 99});
  Plan between = other.plan({-4, -2}, {4, -2});  // uses OMPL's random numbers in between
  ASSERT_TRUE(between.found());
  Planner second(room_with_wall(), kPioneerDisc);
  Plan b = second.plan({-3, 0}, {3, 0});
  ASSERT_TRUE(a.found() && b.found());
  EXPECT_TRUE(same_bits(a.path, b.path));
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_TRUE(same_bits(first.plan({-3, 0}, {3, 0}).path, a.path));  // and again with the same planner
}

TEST(Planner, AnotherSeedStillFindsAFreePath) {
  Planner planner(room_with_wall(), kPioneerDisc, {.seed = 12345});
  expect_path_is_free(planner, planner.plan({-3, 0}, {3, 0}), {-3, 0}, {3, 0});
}

// The planner relies on this behaviour of OMPL 1.5: RNG::setSeed restarts the sequence
// of seeds handed to new RNGs even after some were made. If an OMPL upgrade changes it,
// this test says so before the determinism tests fail mysteriously.
TEST(Planner, OmplRestartsItsSeedSequenceOnSetSeed) {
  ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // OMPL warns that seeding now is late
  ompl::RNG::setSeed(4242);
  ompl::RNG a;
  ompl::RNG::setSeed(4242);
  ompl::RNG b;
  ompl::msg::setLogLevel(level);
  EXPECT_EQ(a.getLocalSeed(), b.getLocalSeed());
  EXPECT_EQ(a.uniform01(), b.uniform01());
}

// The distance transform against brute force on a small random grid.
TEST(ClearanceMap, MatchesBruteForce) {
  world::OccupancyGrid g(37, 23, 0.1, -1, 2);
  std::mt19937 rng(7);
  for (int i = 0; i < 30; ++i) g.set_occupied(static_cast<int>(rng() % 37), static_cast<int>(rng() % 23), true);
  ClearanceMap map(g);
  double half_diagonal = 0.1 * std::sqrt(2.0) / 2;
  for (int y = 0; y < 23; ++y)
    for (int x = 0; x < 37; ++x) {
      double best = 1e9;
      for (int v = 0; v < 23; ++v)
        for (int u = 0; u < 37; ++u)
          if (g.occupied(u, v)) best = std::min(best, std::hypot(u - x, v - y));
      double expected = best == 0 ? 0 : std::max(0.0, best * 0.1 - half_diagonal);
      ASSERT_NEAR(map.cell_clearance(x, y), expected, 1e-6) << x << "," << y;
    }
}

// A segment that cuts only a corner of a cell that is not free is not free, and the
// fraction given back ends in a free cell.
TEST(FreeSpace, ASegmentMayNotCutTheCornerOfABlockedCell) {
  world::OccupancyGrid g(4, 4, 1.0, 0, 0);
  g.set_occupied(1, 1, true);
  ClearanceMap map(g);
  FreeSpace space(map, 0.01);  // every cell but the occupied one is free
  Point2D a{0.5, 1.4}, b{1.5, 2.4};  // through (1.0, 1.9) .. (1.1, 2.0), inside cell (1, 1)
  EXPECT_FALSE(space.segment_free(a, b));
  double t = space.free_fraction(a, b);
  EXPECT_GT(t, 0);
  EXPECT_LT(t, 0.5);
  EXPECT_TRUE(space.free(lerp(a, b, t)));
  EXPECT_TRUE(space.segment_free({0.5, 1.6}, {1.5, 2.6}));  // passes above the corner
  EXPECT_TRUE(space.segment_free({3.5, 3.5}, {0.5, 3.5}));
  EXPECT_EQ(space.free_fraction({1.5, 1.5}, {3.5, 3.5}), 0);  // starts in the blocked cell
}

// The fewest cells of any chain from a's cell to b's: a plain breadth-first search.
size_t fewest_cells(const FreeSpace& space, const world::OccupancyGrid& g, Point2D a, Point2D b) {
  std::vector<int> steps(static_cast<size_t>(g.width() * g.height()), -1);
  std::vector<std::pair<int, int>> queue{{g.cell_x(a.x), g.cell_y(a.y)}};
  steps[static_cast<size_t>(queue[0].second * g.width() + queue[0].first)] = 1;
  for (size_t n = 0; n < queue.size(); ++n) {
    auto [x, y] = queue[n];
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        int nx = x + dx, ny = y + dy;
        if (!space.free_cell(nx, ny) || steps[static_cast<size_t>(ny * g.width() + nx)] >= 0) continue;
        steps[static_cast<size_t>(ny * g.width() + nx)] = steps[static_cast<size_t>(y * g.width() + x)] + 1;
        queue.push_back({nx, ny});
      }
  }
  return static_cast<size_t>(steps[static_cast<size_t>(g.cell_y(b.y) * g.width() + g.cell_x(b.x))]);
}

// The chain the flood fill finds (best first) joins the two cells through free cells that
// touch by an edge or a corner, is about as short as the fewest, and runs along the
// grid's edge as well as anywhere.
TEST(FreeSpace, TheChainIsOfTouchingFreeCellsFromEndToEndAndShort) {
  world::OccupancyGrid g = serpentine();
  ClearanceMap map(g);
  FreeSpace space(map, kPioneer);
  Point2D a{-4, -4.3}, b{4, 4.3};
  std::vector<Point2D> cells = space.chain(a, b);
  ASSERT_FALSE(cells.empty());
  EXPECT_EQ(g.cell_x(cells.front().x), g.cell_x(a.x));
  EXPECT_EQ(g.cell_y(cells.front().y), g.cell_y(a.y));
  EXPECT_EQ(g.cell_x(cells.back().x), g.cell_x(b.x));
  EXPECT_EQ(g.cell_y(cells.back().y), g.cell_y(b.y));
  for (size_t i = 0; i < cells.size(); ++i) {
    EXPECT_TRUE(space.free(cells[i])) << i;
    if (i == 0) continue;
    EXPECT_LE(std::abs(g.cell_x(cells[i].x) - g.cell_x(cells[i - 1].x)), 1) << i;
    EXPECT_LE(std::abs(g.cell_y(cells[i].y) - g.cell_y(cells[i - 1].y)), 1) << i;
  }
  size_t fewest = fewest_cells(space, g, a, b);
  EXPECT_GE(cells.size(), fewest);
  EXPECT_LE(static_cast<double>(cells.size()), 1.1 * static_cast<double>(fewest));

  world::OccupancyGrid open(10, 10, 1.0, 0, 0);  // nothing occupied: the edge cells are free too
  ClearanceMap open_map(open);
  FreeSpace edge(open_map, 0.5);
  EXPECT_EQ(edge.chain({0.5, 0.5}, {9.5, 0.5}).size(), 10u);
  EXPECT_EQ(edge.chain({9.5, 9.5}, {0.5, 0.5}).size(), 10u);
  EXPECT_TRUE(edge.chain({0.5, 0.5}, {10.5, 0.5}).empty());  // off the grid
}

TEST(ClearanceMap, AnEmptyGridIsClearEverywhereOnItAndNowhereOff) {
  ClearanceMap map(world::OccupancyGrid(10, 10, 0.1, 0, 0));
  EXPECT_TRUE(std::isinf(map.clearance({0.5, 0.5})));
  EXPECT_EQ(map.clearance({-0.5, 0.5}), 0);
}

}  // namespace
}  // namespace spbd::control
