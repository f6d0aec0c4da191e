// Navigation where the robot fits (issue 21): the Pioneer 3-DX (0.38 m wide) through
// doorways, up to walls, refused with the nearest place where it fits, the same plan bit
// for bit, and gotos in Stage's UoA robotics lab, with its tables, followed on the
// simulator with no collision.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <numbers>
#include <random>

#include "control/lattice_search.h"
#include "control/pose_lattice.h"
#include "control/pose_space.h"
#include "control/testing.h"
#include "spbd/control/controller.h"
#include "spbd/control/planner.h"
#include "spbd/world/loader.h"

namespace spbd::control {
namespace {

using testing::fill;
using testing::room;

// An 8 m x 4 m room of 2 cm cells, a wall 0.1 m thick across it at x = 0 with a doorway
// `width` wide about y = 0.
world::OccupancyGrid room_with_doorway(double width) {
  world::OccupancyGrid g = room(-4, -2, 8, 4, 0.02);
  fill(g, -0.05, -2, 0.05, -width / 2 - 0.001);
  fill(g, -0.05, width / 2 + 0.001, 0.05, 2);
  return g;
}

const robot::RobotDescription& pioneer() {
  static const robot::RobotDescription d = world::pioneer3dx("robot");
  return d;
}

// Follows a goto on the simulator for at most 90 s.
testing::Run follow(world::OccupancyGrid map, Pose2D start, Point2D goal) {
  world::Simulator sim(testing::world_with(map, start), 1);
  GotoController go(Planner(map, Footprint::of(pioneer())), goal, pioneer().limits);
  return testing::drive(sim, go, 90);
}

// Every leg of a plan, as the robot drives it, keeps the footprint clear: turns at the
// start exactly there, at a corner anywhere about it along the leg the robot came by.
void expect_drivable(const Planner& planner, const Plan& plan, Pose2D start) {
  ASSERT_TRUE(plan.found()) << plan.reason;
  ClearanceMap map(planner.map());
  PoseSpace space(map, planner.footprint(), planner.options().footprint_margin);
  space.allow_near(position(start));  // eased as the planner eases them (Planner::pose_space)
  space.allow_near(start);
  space.allow_near(plan.path.back());
  double came = start.yaw;
  auto turn_fits = [&](size_t i, double from, double to) {
    if (i == 0) return space.turn_fits(plan.path[i], from, to);
    double slack = plan.tight && plan.exact[i] ? planner.options().exact_slack : planner.options().turn_slack;
    return space.turn_fits_about(plan.path[i], came, slack, from, to);
  };
  for (size_t i = 0; i + 1 < plan.path.size(); ++i) {
    double leg = std::atan2(plan.path[i + 1].y - plan.path[i].y, plan.path[i + 1].x - plan.path[i].x);
    double heading = came;
    if (plan.tight && !std::isnan(plan.via[i])) {
      EXPECT_TRUE(turn_fits(i, heading, plan.via[i])) << "corner " << i;
      heading = plan.via[i];
    }
    if (plan.tight) {
      EXPECT_TRUE(turn_fits(i, heading, leg)) << "corner " << i;
    }
    EXPECT_TRUE(space.drive_fits(plan.path[i], plan.path[i + 1], leg)) << "leg " << i;
    came = leg;
  }
}

TEST(Navigation, ThroughADoorwayHalfAMetreWide) {
  world::OccupancyGrid map = room_with_doorway(0.50);
  Planner planner(map, Footprint::of(pioneer()));
  Pose2D start{-2, 0.7, 0};
  Plan plan = planner.plan(start, {2, -0.6});
  expect_drivable(planner, plan, start);
  EXPECT_TRUE(plan.tight) << "the disc of 0.33 m does not pass";
  EXPECT_FALSE(Planner(map, Footprint::of(pioneer()), {.footprint = false}).plan(start, {2, -0.6}).found());
  testing::Run f = follow(map, start, {2, -0.6});
  EXPECT_EQ(f.status, Status::Done) << f.reason;
  EXPECT_FALSE(f.collided);
}

TEST(Navigation, NotThroughADoorwayNarrowerThanTheRobot) {
  Planner planner(room_with_doorway(0.36), Footprint::of(pioneer()));
  Plan plan = planner.plan({-2, 0.7, 0}, {2, -0.6});
  EXPECT_EQ(plan.error, PlanError::NotFound);
  EXPECT_EQ(plan.reason, "no way to (2.00, -0.60) was found: the way is too narrow for the robot (0.38 m wide)");
  EXPECT_EQ(plan.iterations, 0u) << "known before any search";
}

// 0.25 m from the wall's face, in a slot 0.5 m wide between the wall and a crate: the
// disc (0.33 m) would not fit there; the robot does, driven in alongside the wall.
TEST(Navigation, UpToAWallAlongsideIt) {
  world::OccupancyGrid map = room(-4, -2, 8, 4, 0.02);  // the walls' faces at y = -1.98 and 1.98
  fill(map, 0.5, -1.48, 2.5, -1.0);                     // the crate
  Point2D goal{1.5, -1.98 + 0.25};
  testing::Run f = follow(map, {-2, -1.0, 0}, goal);
  EXPECT_EQ(f.status, Status::Done) << f.reason;
  EXPECT_FALSE(f.collided);
  EXPECT_LT(distance(position(f.pose), goal), 0.1);
  EXPECT_LT(std::abs(std::sin(f.pose.yaw)), std::sin(10 * std::numbers::pi / 180)) << "parallel to the wall";
}

// The same slot from beyond its east end, asked to arrive facing east (achieve at(x, y)
// and orientation(0)): the robot cannot turn in the slot, so the plan goes round the
// crate and in from the west; the robot ends there facing east, touching nothing.
TEST(Navigation, UpToAWallFacingTheWayAsked) {
  world::OccupancyGrid map = room(-4, -2, 8, 4, 0.02);
  fill(map, 0.5, -1.48, 2.5, -1.0);
  Point2D goal{1.5, -1.98 + 0.25};
  world::Simulator sim(testing::world_with(map, {3.3, 0, std::numbers::pi}), 1);
  GotoController go(Planner(map, Footprint::of(pioneer())), goal, pioneer().limits, {.heading = 0.0});
  testing::Run f = testing::drive(sim, go, 120);
  EXPECT_EQ(f.status, Status::Done) << f.reason;
  EXPECT_FALSE(f.collided);
  EXPECT_LT(distance(position(f.pose), goal), 0.1);
  EXPECT_LT(std::abs(wrap_angle(f.pose.yaw)), 0.035 + 0.01) << "facing east";
  EXPECT_EQ(go.describe(), "goto(1.5, -1.73) facing 0");
}

// In the open, the robot turns on the spot at the goal to the heading asked for.
TEST(Navigation, TurnsAtTheGoalToTheHeadingAsked) {
  world::OccupancyGrid map = room(-4, -2, 8, 4, 0.02);
  world::Simulator sim(testing::world_with(map, {-2, -1.0, 0}), 1);
  GotoController go(Planner(map, Footprint::of(pioneer())), {1.5, 0.5}, pioneer().limits, {.heading = std::numbers::pi / 2});
  testing::Run f = testing::drive(sim, go, 60);
  EXPECT_EQ(f.status, Status::Done) << f.reason;
  EXPECT_LT(distance(position(f.pose), {1.5, 0.5}), 0.1);
  EXPECT_LT(std::abs(wrap_angle(f.pose.yaw - std::numbers::pi / 2)), 0.035 + 0.01);
}

// A robot that stopped a centimetre from a wall, closer than the footprint margin, can
// still plan with its footprint: near its start the footprint need only not touch.
TEST(Navigation, FromACentimetreOffAWall) {
  world::OccupancyGrid map = room(-4, -2, 8, 4, 0.02);
  fill(map, 0.5, -1.48, 2.5, -1.0);  // the crate of the slot above
  Pose2D start{-2, -1.98 + pioneer().footprint[1].y + 0.01, 0};
  Planner planner(map, Footprint::of(pioneer()));
  Plan plan = planner.plan(start, {1.5, -1.73});
  expect_drivable(planner, plan, start);
  testing::Run f = follow(map, start, {1.5, -1.73});
  EXPECT_EQ(f.status, Status::Done) << f.reason;
  EXPECT_FALSE(f.collided);
}

world::World uoa_lab() {
  auto path = std::filesystem::path(SPBD_SOURCE_DIR) / "../shared/stage-worlds/uoa_robotics_lab.world";
  world::WorldDiagnostics diagnostics;
  auto w = world::load_world(path.lexically_normal().string(), {}, diagnostics);
  if (!w) throw std::runtime_error(diagnostics.render());
  return std::move(*w);
}

TEST(Navigation, AGoalInsideATableIsRefusedWithTheNearestPlace) {
  world::World lab = uoa_lab();
  Planner planner(world::map_of(lab), Footprint::of(lab.robots.at(0).description));
  Plan plan = planner.plan({0, 0, 0}, {-1.398, 0.160});  // the middle of a table
  EXPECT_EQ(plan.error, PlanError::GoalBlocked);
  ASSERT_TRUE(plan.nearest);
  EXPECT_NE(plan.reason.find("the goal (-1.40, 0.16) is inside a wall or too close to one: the robot fits no nearer than ("),
            std::string::npos) << plan.reason;
  EXPECT_TRUE(planner.plan({0, 0, 0}, *plan.nearest).found()) << "the place named can be gone to";
}

TEST(Navigation, TheSamePlanBitForBitWhateverWasPlannedBefore) {
  world::OccupancyGrid map = room_with_doorway(0.50);
  Plan a = Planner(map, Footprint::of(pioneer())).plan({-2, 0.7, 0}, {2, -0.6});
  Plan between = Planner(map, Footprint::of(pioneer()), {.seed = 99}).plan({-3, -1, 1}, {3, 1});
  ASSERT_TRUE(between.found());
  Plan b = Planner(map, Footprint::of(pioneer())).plan({-2, 0.7, 0}, {2, -0.6});
  ASSERT_TRUE(a.found() && b.found() && a.tight);
  ASSERT_EQ(a.path.size(), b.path.size());
  EXPECT_EQ(std::memcmp(a.path.data(), b.path.data(), a.path.size() * sizeof(Point2D)), 0);
  EXPECT_EQ(a.iterations, b.iterations);
}

// A doorway 0.5 m wide in the middle of a wall, and a way round it 1 m wide at its end:
// the disc takes the way round; the footprint's way through the door, about half as long,
// is the plan.
TEST(Navigation, ThroughTheDoorRatherThanTheLongWayRound) {
  world::OccupancyGrid map = room(-4, -2, 8, 4, 0.02);
  fill(map, -0.05, -2, 0.05, -0.251), fill(map, -0.05, 0.251, 0.05, 1.0);
  Pose2D start{-1, -1.4, 0};
  Point2D goal{1, -1.4};
  Plan around = Planner(map, Footprint::of(pioneer()), {.lattice = false}).plan(start, goal);
  ASSERT_TRUE(around.found()) << around.reason;
  EXPECT_GT(around.length(), 6.0);
  Planner planner(map, Footprint::of(pioneer()));
  Plan plan = planner.plan(start, goal);
  expect_drivable(planner, plan, start);
  EXPECT_TRUE(plan.tight);
  EXPECT_LT(plan.length(), 1.10 * 2 * std::hypot(1.0, 1.4));  // straight to the door's middle and on
}

// Without the lattice (OMPL's searches alone, as they are where the lattice holds no way)
// the doorway is still found.
TEST(Navigation, OmplsSearchFindsTheDoorwayWithoutTheLattice) {
  world::OccupancyGrid map = room_with_doorway(0.50);
  Pose2D start{-2, 0.7, 0};
  Planner planner(map, Footprint::of(pioneer()), {.lattice = false});
  Plan plan = planner.plan(start, {2, -0.6});
  expect_drivable(planner, plan, start);
}

// The lattice's way, shortened, against the exhaustive search's shortest for tight goals
// in the lab (the bound is 1.10 times that); each drivable.
TEST(Navigation, TheLatticesWayIsWithinATenthOfTheShortest) {
  world::World lab = uoa_lab();
  world::OccupancyGrid map = world::map_of(lab);
  Footprint footprint = Footprint::of(lab.robots.at(0).description);
  ClearanceMap clearance(map);
  PoseSpace space(clearance, footprint, PlannerOptions{}.footprint_margin);
  testing::Lattice lattice(space, 0.04);
  Planner planner(map, footprint);
  std::mt19937 rng(5);
  for (int tried = 0; tried < 6;) {
    int x = static_cast<int>(rng() % static_cast<unsigned>(lattice.nx())), y = static_cast<int>(rng() % static_cast<unsigned>(lattice.ny()));
    int k = static_cast<int>(rng() % 8);
    if (!lattice.fits(x, y, k)) continue;
    std::vector<double> d = lattice.distances_from(x, y, k);
    std::vector<size_t> goals;
    for (size_t i = 0; i < d.size(); ++i) {
      Point2D p = lattice.point(static_cast<int>(i % static_cast<size_t>(lattice.nx())), static_cast<int>(i / static_cast<size_t>(lattice.nx())));
      if (std::isfinite(d[i]) && d[i] > 1 && clearance.clearance(p) >= 0.22 && clearance.clearance(p) < 0.40) goals.push_back(i);
    }
    if (goals.empty()) continue;
    size_t i = goals[rng() % goals.size()];
    Point2D goal = lattice.point(static_cast<int>(i % static_cast<size_t>(lattice.nx())), static_cast<int>(i / static_cast<size_t>(lattice.nx())));
    Pose2D start = lattice.pose(x, y, k);
    ++tried;
    Plan plan = planner.plan(start, goal);
    SCOPED_TRACE("(" + std::to_string(start.x) + ", " + std::to_string(start.y) + ") to (" + std::to_string(goal.x) + ", " +
                 std::to_string(goal.y) + ")");
    expect_drivable(planner, plan, start);
    EXPECT_LE(plan.length(), 1.10 * d[i]);
  }
}

// The lattice alone, where the way needs a turn the robot cannot make: a corridor just
// wider than the robot, ending in a wall, with the goal behind the robot. The lattice
// holds no way (the robot cannot turn round in it) and says so after a bounded search.
TEST(Navigation, TheLatticeSaysWhenItHoldsNoWay) {
  world::OccupancyGrid map = room(-3, -0.25, 6, 0.5, 0.02);  // 0.5 m wide, the robot 0.38 m and 0.66 m across
  ClearanceMap clearance(map);
  PoseSpace space(clearance, Footprint::of(pioneer()), PlannerOptions{}.footprint_margin);
  Pose2D start{0, 0, 0};
  space.allow_near(start);
  space.allow_near(position(start));
  space.allow_near(Point2D{-2, 0});
  ASSERT_TRUE(space.fits(start));
  SearchResult none = search_lattice(space, start, {-2, 0}, std::nullopt, {{0, 0}, {-2, 0}});
  EXPECT_TRUE(none.path.empty());
  EXPECT_GT(none.iterations, 0u);
  SearchResult ahead = search_lattice(space, start, {2, 0}, std::nullopt, {{0, 0}, {2, 0}});
  EXPECT_EQ(ahead.path.size(), 2u);  // straight on
}

// A few random pairs of the benchmark's corpus (bench/navigation_bench.cpp) in the lab:
// goals 0.22-0.40 m from the nearest obstacle, which the lattice search joins to the
// start, each reached with no collision.
TEST(Navigation, TightGoalsInTheUoaLabAreReached) {
  world::World lab = uoa_lab();
  world::OccupancyGrid map = world::map_of(lab);
  Footprint footprint = Footprint::of(lab.robots.at(0).description);
  ClearanceMap clearance(map);
  PoseSpace space(clearance, footprint, PlannerOptions{}.footprint_margin);
  testing::Lattice lattice(space, 0.04);
  Planner planner(map, footprint);
  std::mt19937 rng(11);
  int tried = 0;
  while (tried < 4) {
    int x = static_cast<int>(rng() % static_cast<unsigned>(lattice.nx())), y = static_cast<int>(rng() % static_cast<unsigned>(lattice.ny()));
    if (!lattice.fits(x, y, 0)) continue;
    std::vector<double> d = lattice.distances_from(x, y, 0);
    std::vector<Point2D> goals;
    for (size_t i = 0; i < d.size(); ++i) {
      Point2D p = lattice.point(static_cast<int>(i % static_cast<size_t>(lattice.nx())), static_cast<int>(i / static_cast<size_t>(lattice.nx())));
      if (std::isfinite(d[i]) && d[i] > 1 && clearance.clearance(p) >= 0.22 && clearance.clearance(p) < 0.40) goals.push_back(p);
    }
    if (goals.empty()) continue;
    Point2D goal = goals[rng() % goals.size()];
    Pose2D start = lattice.pose(x, y, 0);
    ++tried;
    world::World w = lab;
    w.robots.at(0).start = start;
    world::Simulator sim(std::move(w), 1);
    GotoController go(planner, goal, sim.robot(0).description().limits);
    testing::Run run = testing::drive(sim, go, 120);
    EXPECT_EQ(run.status, Status::Done) << "(" << start.x << ", " << start.y << ") to (" << goal.x << ", " << goal.y << "): " << run.reason;
    EXPECT_FALSE(run.collided) << "(" << start.x << ", " << start.y << ") to (" << goal.x << ", " << goal.y << ")";
  }
}

// Found in the benchmark's corpus: a start by a table's leg, from which OMPL's simplifier
// made a path whose second corner had only ever been checked the other way round (a leg
// turns at its start, then at its end: not the same motion backwards). The robot drove it
// into the leg. Each leg is now checked in the path's order, and each corner's turn about
// the corner, where the robot may in fact turn.
TEST(Navigation, ALegIsCheckedAsTheRobotDrivesItNotBackwards) {
  world::World lab = uoa_lab();
  Pose2D start{-1.32, -4.40, -std::numbers::pi / 2};
  Point2D goal{0.68, 7.00};
  Planner planner(world::map_of(lab), Footprint::of(lab.robots.at(0).description));
  Plan plan = planner.plan(start, goal);
  expect_drivable(planner, plan, start);
  world::World w = lab;
  w.robots.at(0).start = start;
  world::Simulator sim(std::move(w), 1);
  GotoController go(planner, goal, sim.robot(0).description().limits);
  testing::Run run = testing::drive(sim, go, 120);
  EXPECT_EQ(run.status, Status::Done) << run.reason;
  EXPECT_FALSE(run.collided);
}

}  // namespace
}  // namespace spbd::control
