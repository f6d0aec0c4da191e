// turn_to, turn_by and move_by on a simulated Pioneer, and the promises every
// controller keeps (limits, zero velocity at the end, failing when stalled).
#include "spbd/control/controller.h"

#include <gtest/gtest.h>

#include <numbers>

#include "control/geometry.h"
#include "control/testing.h"

namespace spbd::control {
namespace {

using testing::drive;
using testing::room;
using testing::world_with;

constexpr double kDeg = std::numbers::pi / 180;

world::Simulator pioneer_in_a_room(Pose2D start) { return world::Simulator(world_with(room(-10, -10, 20, 20), start), 1); }

TEST(TurnTo, TurnsTheShortWayAcrossTheWrap) {
  auto sim = pioneer_in_a_room({0, 0, 170 * kDeg});
  TurnToController turn(-170 * kDeg, sim.robot(0).description().limits);
  EXPECT_EQ(turn.describe(), "turn_to(-170)");
  bool ever_right = false;
  testing::Run run = drive(sim, turn, 10, [&](const TickResult& t) { ever_right = ever_right || t.velocity.angular < 0; });
  ASSERT_EQ(run.status, Status::Done) << run.reason;
  EXPECT_FALSE(ever_right) << "from 170 to -170 degrees is 20 degrees to the left";
  EXPECT_NEAR(wrap_angle(run.pose.yaw - (-170 * kDeg)), 0, 2 * kDeg);
  EXPECT_LT(run.seconds, 2.0);  // 20 degrees, not 340
  EXPECT_TRUE(run.within_limits);
  EXPECT_TRUE(run.stopped_at_end);
}

TEST(TurnTo, TurnsRightWhenThatIsShorter) {
  auto sim = pioneer_in_a_room({0, 0, 0});
  TurnToController turn(-90 * kDeg, sim.robot(0).description().limits);
  bool ever_left = false;
  testing::Run run = drive(sim, turn, 10, [&](const TickResult& t) { ever_left = ever_left || t.velocity.angular > 0; });
  ASSERT_EQ(run.status, Status::Done);
  EXPECT_FALSE(ever_left);
  EXPECT_NEAR(wrap_angle(run.pose.yaw + 90 * kDeg), 0, 2 * kDeg);
}

TEST(TurnBy, TurnsThreeQuartersOfACircleNotAQuarterBack) {
  auto sim = pioneer_in_a_room({0, 0, 0});
  TurnByController turn(270 * kDeg, sim.robot(0).description().limits);
  EXPECT_EQ(turn.describe(), "turn_by(270)");
  bool ever_right = false;
  testing::Run run = drive(sim, turn, 20, [&](const TickResult& t) { ever_right = ever_right || t.velocity.angular < 0; });
  ASSERT_EQ(run.status, Status::Done) << run.reason;
  EXPECT_FALSE(ever_right);
  EXPECT_NEAR(turn.turned(), 270 * kDeg, 2 * kDeg);
  EXPECT_NEAR(wrap_angle(run.pose.yaw - 270 * kDeg), 0, 2 * kDeg);  // at rest, after any coasting
  EXPECT_TRUE(run.within_limits);
  EXPECT_TRUE(run.stopped_at_end);
}

TEST(TurnBy, ANegativeAngleTurnsRight) {
  auto sim = pioneer_in_a_room({0, 0, 0});
  TurnByController turn(-400 * kDeg, sim.robot(0).description().limits);
  testing::Run run = drive(sim, turn, 20);
  ASSERT_EQ(run.status, Status::Done);
  EXPECT_NEAR(turn.turned(), -400 * kDeg, 2 * kDeg);
  EXPECT_NEAR(wrap_angle(run.pose.yaw + 40 * kDeg), 0, 2 * kDeg);
}

TEST(MoveBy, OneMetreForward) {
  auto sim = pioneer_in_a_room({1, 2, 30 * kDeg});
  MoveByController move(1.0, sim.robot(0).description().limits);
  EXPECT_EQ(move.describe(), "move_by(1)");
  EXPECT_EQ(MoveByController(-2.5e300, sim.robot(0).description().limits).describe(), "move_by(-2.5e+300)");
  testing::Run run = drive(sim, move, 10);
  ASSERT_EQ(run.status, Status::Done) << run.reason;
  EXPECT_NEAR(std::hypot(run.pose.x - 1, run.pose.y - 2), 1.0, 0.02);
  EXPECT_NEAR(run.pose.x, 1 + std::cos(30 * kDeg), 0.02);  // straight along the heading
  EXPECT_NEAR(run.pose.y, 2 + std::sin(30 * kDeg), 0.02);
  EXPECT_NEAR(wrap_angle(run.pose.yaw - 30 * kDeg), 0, 1 * kDeg);
  EXPECT_TRUE(run.within_limits);
  EXPECT_TRUE(run.stopped_at_end);
}

TEST(MoveBy, HalfAMetreBackward) {
  auto sim = pioneer_in_a_room({0, 0, 0});
  MoveByController move(-0.5, sim.robot(0).description().limits);
  bool ever_forward = false;
  testing::Run run = drive(sim, move, 10, [&](const TickResult& t) { ever_forward = ever_forward || t.velocity.linear > 0; });
  ASSERT_EQ(run.status, Status::Done) << run.reason;
  EXPECT_FALSE(ever_forward);
  EXPECT_NEAR(run.pose.x, -0.5, 0.02);
  EXPECT_NEAR(run.pose.y, 0, 0.01);
  EXPECT_NEAR(move.moved(), -0.5, 0.02);
}

// Without a true pose, the controllers go by odometry (which starts at zero where the
// robot starts): a robot whose odometry errs moves by what its odometry says.
TEST(MoveBy, GoesByOdometryWhenThereIsNoTruePose) {
  world::World w = world_with(room(-10, -10, 20, 20), {2, 0, 0});
  w.robots[0].ground_truth = false;
  w.robots[0].odometry_error = {0.03, 0.03, 0.05};
  world::Simulator sim(w, 1);
  ASSERT_FALSE(sim.robot(0).sense().true_pose.has_value());
  MoveByController move(1.0, sim.robot(0).description().limits);
  testing::Run run = drive(sim, move, 10);
  ASSERT_EQ(run.status, Status::Done);
  EXPECT_NEAR(sim.robot(0).sense().odometry.x, 1.0, 0.03);
}

TEST(Stall, ARobotDrivingIntoAWallFails) {
  world::OccupancyGrid g = room(-10, -10, 20, 20);
  testing::fill(g, 1.0, -2, 1.2, 2);  // a wall 1 m ahead
  world::Simulator sim(world_with(g, {0, 0, 0}), 1);
  MoveByController move(3.0, sim.robot(0).description().limits);
  testing::Run run = drive(sim, move, 20);
  ASSERT_EQ(run.status, Status::Failed);
  EXPECT_EQ(run.reason.rfind("the robot is stuck against an obstacle at (", 0), 0u) << run.reason;
  EXPECT_TRUE(run.stopped_at_end);
  EXPECT_FALSE(sim.collisions().empty());
  EXPECT_LT(run.pose.x, 1.0);
}

// A wall 1 m ahead of a Pioneer at the origin, and a move_by that drives it in.
world::Simulator pioneer_before_a_wall() {
  world::OccupancyGrid g = room(-10, -10, 20, 20);
  testing::fill(g, 1.0, -2, 1.2, 2);
  return world::Simulator(world_with(g, {0, 0, 0}), 1);
}
testing::Run drive_into_the_wall(world::Simulator& sim) {
  MoveByController into(3.0, sim.robot(0).description().limits);
  return drive(sim, into, 20);
}

// A robot left against a wall (a command drove it in) can still turn: the turn backs it
// out of the contact first, then turns it, without failing as stuck.
TEST(WayOut, ATurnBegunAgainstAWallBacksAwayFirst) {
  world::Simulator sim = pioneer_before_a_wall();
  testing::Run stuck = drive_into_the_wall(sim);
  ASSERT_EQ(stuck.status, Status::Failed);
  TurnByController turn(90 * kDeg, sim.robot(0).description().limits);
  bool backed = false;
  testing::Run run = drive(sim, turn, 20, [&](const TickResult& t) { backed = backed || t.velocity.linear < 0; });
  ASSERT_EQ(run.status, Status::Done) << run.reason;
  EXPECT_TRUE(backed);
  EXPECT_LT(run.pose.x, stuck.pose.x - 0.09);
  EXPECT_NEAR(wrap_angle(run.pose.yaw - 90 * kDeg), 0, 3 * kDeg);
}

// Backing away is the way out itself: move_by(-0.3) from the wall moves 0.3 m, not more.
TEST(WayOut, BackingAwayNeedsNoWayOut) {
  world::Simulator sim = pioneer_before_a_wall();
  testing::Run stuck = drive_into_the_wall(sim);
  ASSERT_EQ(stuck.status, Status::Failed);
  MoveByController back(-0.3, sim.robot(0).description().limits);
  testing::Run run = drive(sim, back, 20);
  ASSERT_EQ(run.status, Status::Done) << run.reason;
  EXPECT_NEAR(stuck.pose.x - run.pose.x, 0.3, 0.03);
}

// Held on both sides, there is no way out: the command fails as stuck once the stall
// timeout passes, and says so.
TEST(WayOut, HeldOnBothSidesTheCommandFails) {
  robot::MotionLimits limits;
  TurnByController turn(1.0, limits);
  robot::SensorFrame f;
  f.bumpers.front = f.bumpers.back = true;
  turn.start(f);
  TickResult t;
  for (int i = 0; i <= 12; ++i) f.time = 0.1 * i, t = turn.tick(f);
  EXPECT_EQ(t.status, Status::Failed);
  EXPECT_EQ(t.reason.rfind("the robot is stuck against an obstacle at (", 0), 0u) << t.reason;
}

// Pressed in front, the way out is straight back at its own speed, nothing turned.
TEST(WayOut, PressedInFrontItBacksStraightAway) {
  robot::MotionLimits limits;
  TurnByController turn(1.0, limits);
  robot::SensorFrame f;
  f.bumpers.front = true;
  turn.start(f);
  TickResult t = turn.tick(f);
  EXPECT_EQ(t.status, Status::Running);
  EXPECT_DOUBLE_EQ(t.velocity.linear, -ControllerOptions{}.way_out_speed);
  EXPECT_EQ(t.velocity.angular, 0);
  f.bumpers.front = false;
  f.odometry.x = -0.05;  // clear, but not yet far enough
  EXPECT_LT(turn.tick(f).velocity.linear, 0);
  f.odometry.x = -0.11;
  t = turn.tick(f);
  EXPECT_EQ(t.velocity.linear, 0);
  EXPECT_GT(t.velocity.angular, 0);  // the turn itself
}

// The stall watch on hand-made frames: a bump that passes is no failure; one that lasts
// longer than stall_timeout is.
TEST(Stall, OnlyAStallThatLastsFails) {
  robot::MotionLimits limits;
  MoveByController move(1.0, limits);
  robot::SensorFrame f;
  move.start(f);
  f.time = 0.1, f.stalled = true;
  EXPECT_EQ(move.tick(f).status, Status::Running);
  f.time = 0.2, f.stalled = false;
  EXPECT_EQ(move.tick(f).status, Status::Running);
  f.bumpers.front = true;
  for (f.time = 0.3; f.time < 1.25; f.time += 0.1) ASSERT_EQ(move.tick(f).status, Status::Running) << f.time;
  f.time = 1.35;
  TickResult t = move.tick(f);
  EXPECT_EQ(t.status, Status::Failed);
  EXPECT_EQ(t.velocity.linear, 0);
  EXPECT_EQ(t.velocity.angular, 0);
}

TEST(Controller, DoneIsFinalAndStill) {
  robot::MotionLimits limits;
  TurnToController turn(0.0, limits);
  robot::SensorFrame f;  // already facing 0
  TickResult t = turn.tick(f);  // starts itself
  EXPECT_EQ(t.status, Status::Done);
  f.true_pose = Pose2D{0, 0, 1.0};  // even if the robot is turned afterwards
  t = turn.tick(f);
  EXPECT_EQ(t.status, Status::Done);
  EXPECT_EQ(t.velocity.angular, 0);
}

TEST(Controller, VelocitiesStayWithinTheLimits) {
  robot::MotionLimits limits{0.2, 0.3, 1.0, 1.0};
  TurnByController turn(10.0, limits);
  MoveByController move(-10.0, limits);
  robot::SensorFrame f;
  turn.start(f), move.start(f);
  EXPECT_DOUBLE_EQ(turn.tick(f).velocity.angular, 0.3);
  EXPECT_DOUBLE_EQ(move.tick(f).velocity.linear, -0.2);
}

TEST(Controller, TheTruePoseWinsOverOdometry) {
  robot::MotionLimits limits;
  TurnToController turn(1.0, limits);
  robot::SensorFrame f;
  f.odometry.yaw = 1.0;  // odometry says done
  f.true_pose = Pose2D{0, 0, 0};
  EXPECT_EQ(turn.tick(f).status, Status::Running);
  f.true_pose.reset();
  EXPECT_EQ(turn.tick(f).status, Status::Done);
}

}  // namespace
}  // namespace spbd::control
