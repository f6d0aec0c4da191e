// goto on a simulated Pioneer: the example hall around its pillar, a box that is not on
// the planner's map, failures with their reasons, and the same run twice.
#include <gtest/gtest.h>

#include "control/geometry.h"
#include "control/testing.h"
#include "spbd/control/controller.h"

namespace spbd::control {
namespace {

using testing::drive;

struct Hall {
  world::World world = testing::patrol_world();
  Planner planner{testing::static_map(world), Footprint::of(world.robots.at(0).description)};
};

const robot::MotionLimits& limits_of(const world::World& w) { return w.robots.at(0).description.limits; }

TEST(Goto, ReachesGoalsAroundThePillarOfTheHall) {
  Hall hall;
  world::Simulator sim(hall.world, 1);
  // The pillar stands at (5, 2); the second and third legs cross it.
  for (Point2D goal : {Point2D{3, 2}, Point2D{7, 2}, Point2D{5, 0.6}, Point2D{5, 3.2}, Point2D{0, 0}}) {
    GotoController go(hall.planner, goal, limits_of(hall.world));
    testing::Run run = drive(sim, go, 60);
    ASSERT_EQ(run.status, Status::Done) << go.describe() << ": " << run.reason;
    EXPECT_LT(run.seconds, 30) << go.describe();  // each leg is under 7 m, at up to 0.5 m/s
    EXPECT_LT(distance(position(run.pose), goal), 0.10) << go.describe();
    EXPECT_TRUE(run.within_limits);
    EXPECT_TRUE(run.stopped_at_end);
  }
  EXPECT_TRUE(sim.collisions().empty()) << "hit " << sim.collisions().front().with;
}

TEST(Goto, ThePathGoesAroundThePillar) {
  Hall hall;
  Plan plan = hall.planner.plan({3, 2}, {7, 2});
  ASSERT_TRUE(plan.found()) << plan.reason;
  EXPECT_FALSE(plan.straight);
  EXPECT_GT(plan.length(), 4.0);
  EXPECT_LT(plan.length(), 4.8);
}

// What the studio draws as the planned trajectory: the corners still to go, ending at the
// goal, fewer as the robot passes them.
TEST(Goto, ThePathAheadShrinksAsTheRobotGoesAndEndsAtTheGoal) {
  Hall hall;
  world::Simulator sim(hall.world, 1);
  sim.robot(0).wait(0.1);  // somewhere to start from
  GotoController go(hall.planner, {7, 2}, limits_of(hall.world));  // round the pillar at (5, 2)
  EXPECT_TRUE(go.path_ahead().empty()) << "not planned before it starts";
  size_t first = 0, least = 100;
  testing::Run run = drive(sim, go, 60, [&](const TickResult&) {
    std::vector<Point2D> ahead = go.path_ahead();
    if (ahead.empty()) return;
    if (!first) first = ahead.size();
    least = std::min(least, ahead.size());
    EXPECT_LT(distance(ahead.back(), {7, 2}), 1e-9);
  });
  ASSERT_EQ(run.status, Status::Done) << run.reason;
  EXPECT_GT(first, 1u) << "corners round the pillar";
  EXPECT_EQ(least, 1u) << "the last leg has the goal alone ahead";
}

// The hall with a box on the way from the start to (8, 0.5) that the planner's map lacks.
struct HallWithABox {
  world::World world = [] {
    world::World w = testing::patrol_world();
    world::WorldObject box;
    box.name = "box";
    box.pose = {4, 0.2, 0};
    box.shapes = {{{-0.3, -0.3}, {0.3, -0.3}, {0.3, 0.3}, {-0.3, 0.3}}};
    w.objects.push_back(box);
    return w;
  }();
  Planner planner{testing::static_map(world, {"box"}), Footprint::of(world.robots.at(0).description)};
};

TEST(Goto, PlansAgainAroundABoxThatIsNotOnTheMap) {
  HallWithABox hall;
  ASSERT_TRUE(hall.planner.plan({0, 0}, {8, 0.5}).straight) << "the planner should not know of the box";
  world::Simulator sim(hall.world, 1);
  GotoController go(hall.planner, {8, 0.5}, limits_of(hall.world));
  testing::Run run = drive(sim, go, 60);
  ASSERT_EQ(run.status, Status::Done) << run.reason;
  EXPECT_GE(go.replans(), 1);
  EXPECT_FALSE(go.planner().segment_free({0, 0}, {8, 0.5})) << "the box is on the controller's map now";
  EXPECT_TRUE(hall.planner.segment_free({0, 0}, {8, 0.5})) << "but not on the map it was given";
  EXPECT_LT(distance(position(run.pose), {8, 0.5}), 0.10);
  EXPECT_TRUE(sim.collisions().empty()) << "hit " << sim.collisions().front().with;
}

TEST(Goto, GivesUpAfterTheReplansAllowed) {
  HallWithABox hall;
  world::Simulator sim(hall.world, 1);
  GotoController go(hall.planner, {8, 0.5}, limits_of(hall.world), {.max_replans = 0});
  testing::Run run = drive(sim, go, 60);
  ASSERT_EQ(run.status, Status::Failed);
  EXPECT_EQ(run.reason, "the way to (8.00, 0.50) is blocked by something that is not on the map");
  EXPECT_TRUE(run.stopped_at_end);
  EXPECT_TRUE(sim.collisions().empty());
}

TEST(Goto, GivesUpWhenTheBoxClosesTheOnlyWay) {
  // A corridor 1.2 m wide, 6 m long; a box not on the map fills it half way along.
  world::OccupancyGrid g = testing::room(-1, -0.6, 8, 1.2);
  world::World w = testing::world_with(g, {0, 0, 0});
  world::WorldObject box;
  box.name = "box";
  box.pose = {3, 0, 0};
  box.shapes = {{{-0.2, -0.6}, {0.2, -0.6}, {0.2, 0.6}, {-0.2, 0.6}}};
  w.objects.push_back(box);
  world::Simulator sim(w, 1);
  GotoController go(Planner(g, Footprint::of(w.robots[0].description)), {6, 0}, limits_of(w));
  testing::Run run = drive(sim, go, 60);
  ASSERT_EQ(run.status, Status::Failed);
  EXPECT_EQ(run.reason, "no way to (6.00, 0.00) was found: it may be enclosed");
  EXPECT_TRUE(run.stopped_at_end);
  EXPECT_TRUE(sim.collisions().empty());
}

TEST(Goto, AGoalInAWallFailsAtOnceWithTheReason) {
  Hall hall;
  world::Simulator sim(hall.world, 1);
  GotoController go(hall.planner, {12, 3}, limits_of(hall.world));
  testing::Run run = drive(sim, go, 5);
  EXPECT_EQ(run.status, Status::Failed);
  EXPECT_EQ(run.reason, "the goal (12.00, 3.00) is inside a wall or too close to one: "
                        "the robot fits no nearer than (11.71, 2.99), 0.29 m away");
  EXPECT_EQ(run.seconds, 0);
}

TEST(Goto, TheSameRunTwiceEndsInTheSamePose) {
  auto run_once = [] {
    Hall hall;
    world::Simulator sim(hall.world, 7);
    std::vector<Pose2D> ends;
    for (Point2D goal : {Point2D{7, 2}, Point2D{2, 3}}) {
      GotoController go(hall.planner, goal, limits_of(hall.world));
      EXPECT_EQ(drive(sim, go, 60).status, Status::Done);
      ends.push_back(sim.true_pose(0));
    }
    return ends;
  };
  std::vector<Pose2D> a = run_once(), b = run_once();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
    EXPECT_EQ(a[i].yaw, b[i].yaw);
  }
}

TEST(Goto, DescribesItself) {
  Hall hall;
  EXPECT_EQ(GotoController(hall.planner, {10, 0.5}, limits_of(hall.world)).describe(), "goto(10, 0.5)");
}

}  // namespace
}  // namespace spbd::control
