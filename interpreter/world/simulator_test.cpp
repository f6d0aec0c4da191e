// Unit tests of the simulator against closed forms: kinematics, limits, collisions,
// rangers, fiducials, odometry error, moving objects, determinism.
#include "spbd/world/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>

#include "world/geometry.h"
#include "world/ray_caster.h"

namespace spbd::world {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// An empty 20 m x 20 m room centred on the origin, walls one cell thick.
World room(double resolution = 0.05) {
  World w;
  int n = static_cast<int>(std::lround(20 / resolution));
  w.grid = OccupancyGrid(n, n, resolution, -10, -10);
  for (int i = 0; i < n; ++i) {
    w.grid.set_occupied(i, 0, true), w.grid.set_occupied(i, n - 1, true);
    w.grid.set_occupied(0, i, true), w.grid.set_occupied(n - 1, i, true);
  }
  return w;
}

RobotSpec pioneer_at(Pose2D start, bool noiseless = true) {
  RobotSpec r;
  r.description = pioneer3dx("r0");
  r.start = start;
  if (noiseless) r.odometry_error = {0, 0, 0};
  return r;
}

// Unlimited acceleration, so that motion is the closed form from the first step.
RobotSpec instant(RobotSpec r) {
  r.description.limits.max_linear_accel = 1e9;
  r.description.limits.max_angular_accel = 1e9;
  return r;
}

TEST(Simulator, OneMetreAtHalfAMetrePerSecondTakesTwoSeconds) {
  World w = room();
  w.robots.push_back(instant(pioneer_at({0, 0, 0})));
  Simulator sim(w, 1);
  robot::Robot& r = sim.robot(0);
  r.act({0.5, 0});
  r.wait(2.0);
  robot::SensorFrame f = r.sense();
  EXPECT_NEAR(f.time, 2.0, 1e-12);
  ASSERT_TRUE(f.true_pose.has_value());
  EXPECT_NEAR(f.true_pose->x, 1.0, 1e-3);
  EXPECT_NEAR(f.true_pose->y, 0.0, 1e-3);
  EXPECT_NEAR(f.odometry.x, 1.0, 1e-3);  // no odometry error configured
}

TEST(Simulator, TurningFollowsTheArcExactly) {
  World w = room();
  w.robots.push_back(instant(pioneer_at({0, 0, 0})));
  Simulator sim(w, 1);
  robot::Robot& r = sim.robot(0);
  r.act({std::numbers::pi / 8, std::numbers::pi / 8});  // a quarter circle of radius 1 m in 4 s
  r.wait(4.0);
  Pose2D p = *r.sense().true_pose;
  EXPECT_NEAR(p.x, 1.0, 1e-6);
  EXPECT_NEAR(p.y, 1.0, 1e-6);
  EXPECT_NEAR(p.yaw, 90 * kDeg, 1e-6);
}

TEST(Simulator, VelocityAndAccelerationStayWithinTheLimits) {
  World w = room();
  w.robots.push_back(pioneer_at({0, 0, 0}));  // 0.5 m/s, 0.5 m/s^2
  Simulator sim(w, 1);
  robot::Robot& r = sim.robot(0);
  r.act({3.0, 0});
  r.wait(0.5);
  EXPECT_NEAR(r.sense().velocity.linear, 0.25, 1e-9);
  r.wait(1.5);
  EXPECT_NEAR(r.sense().velocity.linear, 0.5, 1e-9);
  r.act({0, 10});
  r.wait(5);
  EXPECT_NEAR(r.sense().velocity.angular, 90 * kDeg, 1e-9);
}

TEST(Simulator, ACollisionStopsTheRobotAndPressesTheFrontBumper) {
  World w = room();
  w.robots.push_back(instant(pioneer_at({8, 0, 0})));  // the wall is at x = 9.95
  Simulator sim(w, 1);
  robot::Robot& r = sim.robot(0);
  r.act({0.5, 0});
  r.wait(6);
  robot::SensorFrame f = r.sense();
  EXPECT_TRUE(f.stalled);
  EXPECT_TRUE(f.bumpers.front);
  EXPECT_FALSE(f.bumpers.back);
  EXPECT_LT(f.true_pose->x + 0.1875, 9.95);  // the front edge stopped short of the wall
  EXPECT_GT(f.true_pose->x + 0.1875, 9.95 - 0.06);
  ASSERT_EQ(sim.collisions().size(), 1u);
  EXPECT_EQ(sim.collisions()[0].with, "wall");
  r.act({-0.5, 0});  // backing away frees it
  r.wait(1);
  EXPECT_FALSE(r.sense().stalled);
  EXPECT_FALSE(r.sense().bumpers.any());
}

// stage_ros's reset_positions: back at the start, still and free, seen anew at once (its
// readings of this step were found at the old pose); odometry goes on, as Stage's does.
TEST(Simulator, PutBackARobotStandsAtItsStartUnstalledAndSeesFromThere) {
  World w = room();
  w.robots.push_back(instant(pioneer_at({8, 0, 0})));
  Simulator sim(w, 1);
  robot::Robot& r = sim.robot(0);
  float ahead = r.sense().scans.at(0).ranges[90];
  r.act({0.5, 0});
  r.wait(6);
  robot::SensorFrame crashed = r.sense();
  ASSERT_TRUE(crashed.stalled);
  sim.put_robots_back();
  robot::SensorFrame f = r.sense();
  EXPECT_FALSE(f.stalled);
  EXPECT_FALSE(f.bumpers.any());
  EXPECT_EQ(f.velocity.linear, 0);
  EXPECT_NEAR(f.true_pose->x, 8, 1e-12);
  EXPECT_EQ(f.scans.at(0).ranges[90], ahead);
  EXPECT_NEAR(f.odometry.x, crashed.odometry.x, 1e-12);
  r.wait(1);  // its command was taken away with it
  EXPECT_NEAR(r.sense().true_pose->x, 8, 1e-12);
}

// Robots driving at each other, each moving in turn: none moves into where another has
// just gone, and each stops against the other, naming it. The first to move in a step
// closes the gap before the second is tried, so the second must see it where it now is
// (fast robots: each goes farther in a step than their bounding circles allow).
TEST(Simulator, RobotsDrivingAtEachOtherStopWithoutOverlappingAndNameEachOther) {
  for (double gap : {0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3}) {
    World w = room();
    RobotSpec a = instant(pioneer_at({-gap, 0, 0})), b = instant(pioneer_at({gap, 0.02, std::numbers::pi}));
    a.description.name = "a", b.description.name = "b";
    a.description.limits.max_linear = b.description.limits.max_linear = 4;
    w.robots = {a, b};
    Simulator sim(w, 1);
    sim.robot(0).act({4, 0});
    sim.robot(1).act({4, 0});
    for (int step = 0; step < 40; ++step) {
      sim.step();
      auto at = [&](size_t i) { return transform(sim.true_pose(i), w.robots[i].description.footprint); };
      ASSERT_FALSE(polygons_overlap(at(0), at(1))) << "gap " << gap << ", step " << step;
    }
    ASSERT_EQ(sim.collisions().size(), 2u) << gap;
    EXPECT_EQ(sim.collisions()[0].with, sim.collisions()[0].robot == "a" ? "b" : "a");
    EXPECT_EQ(sim.collisions()[1].with, sim.collisions()[1].robot == "a" ? "b" : "a");
    EXPECT_TRUE(sim.robot(0).sense().bumpers.front);
    EXPECT_TRUE(sim.robot(1).sense().bumpers.front);
  }
}

TEST(Simulator, LaserRangesMatchTheGeometryOfTheRoom) {
  World w = room(0.02);
  w.robots.push_back(pioneer_at({0, 0, 0}));
  w.robots[0].description.sensors[0].range_max = 20;
  Simulator sim(w, 1);
  robot::RangeScan s = sim.robot(0).sense().scans.at(0);
  ASSERT_EQ(s.ranges.size(), 180u);
  EXPECT_NEAR(s.angle_min, -90 * kDeg, 1e-12);
  // The inner face of the wall ahead is at x = 9.98; at bearing b the range is 9.98 / cos(b).
  for (size_t k = 0; k < s.ranges.size(); ++k) {
    double b = s.angle_min + static_cast<double>(k) * s.angle_increment;
    double expected = std::abs(b) < 45 * kDeg ? 9.98 / std::cos(b) : 9.98 / std::abs(std::sin(b));
    EXPECT_NEAR(s.ranges[k], expected, 0.001) << "beam " << k;
  }
}

TEST(Simulator, LaserSeesObjectsAndReportsMaxRangeWhenNothingIsNear) {
  World w = room();
  w.robots.push_back(pioneer_at({0, 0, 0}));
  WorldObject box;
  box.name = "box";
  box.pose = {2, 0, 0};
  box.shapes = {{{-0.25, -0.25}, {0.25, -0.25}, {0.25, 0.25}, {-0.25, 0.25}}};
  w.objects.push_back(box);
  Simulator sim(w, 1);
  robot::RangeScan s = sim.robot(0).sense().scans.at(0);
  double b = s.angle_min + 90 * s.angle_increment;  // beam 90 is half a degree left of ahead
  EXPECT_NEAR(s.ranges[90], 1.75 / std::cos(b), 1e-6);  // the box's near face
  EXPECT_FLOAT_EQ(s.ranges[0], 8.0f);          // to the right: the wall is 10 m away, beyond 8 m
}

TEST(Simulator, FiducialsWithinRangeAndFieldOfViewAreSeenUnlessOccluded) {
  World w = room();
  w.robots.push_back(pioneer_at({0, 0, 0}));
  auto marker = [](const char* name, double x, double y, int id) {
    WorldObject o;
    o.name = name;
    o.pose = {x, y, 0};
    o.shapes = {{{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}}};
    o.fiducial_return = id;
    return o;
  };
  w.objects.push_back(marker("ahead", 3, 1, 7));
  w.objects.push_back(marker("behind", -3, 0, 8));  // outside the 180 degree field of view
  w.objects.push_back(marker("hidden", 6, 0, 9));   // behind the wall below
  w.objects.push_back(marker("far", 0, 9, 10));     // beyond 8 m
  w.objects.push_back(marker("unread", 0, 6, 11));  // seen, but beyond the 5 m at which ids are read
  for (int y = 190; y < 210; ++y) w.grid.set_occupied(300, y, true);  // a wall at x = 5
  Simulator sim(w, 1);
  auto seen = sim.robot(0).sense().fiducials;
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[1].id, 0);
  EXPECT_NEAR(seen[1].range, 6, 1e-9);
  EXPECT_EQ(seen[0].id, 7);
  EXPECT_NEAR(seen[0].range, std::hypot(3, 1), 1e-9);
  EXPECT_NEAR(seen[0].bearing, std::atan2(1, 3), 1e-9);
}

// A robot with a fiducial finder and no ranger at all still sees markers, on one thread
// and on two (it is sensed like the others, without beams).
TEST(Simulator, AFinderWithoutRangersSeesMarkers) {
  for (unsigned threads : {1u, 2u}) {
    World w = room();
    w.threads = threads;
    for (int k = 0; k < 2; ++k) {
      RobotSpec r = pioneer_at({k * 2.0, 0, 0});
      r.description.name = "r" + std::to_string(k);
      r.description.sensors.erase(r.description.sensors.begin());  // the laser: only the finder is left
      r.fiducial_return = 5 + k;
      w.robots.push_back(r);
    }
    Simulator sim(w, 1);
    robot::SensorFrame f = sim.robot(0).sense();
    EXPECT_TRUE(f.scans.empty());
    ASSERT_EQ(f.fiducials.size(), 1u) << threads;
    EXPECT_EQ(f.fiducials[0].id, 6);
    EXPECT_NEAR(f.fiducials[0].range, 2, 1e-9);
    EXPECT_TRUE(sim.robot(1).sense().fiducials.empty());  // r0 is behind it
  }
}

// A robot's own body does not hide its marker: seen from behind and to the side, along
// the diagonal of a Pioneer's back corner (0.33 m from its centre, more than the 0.3 m
// allowed before the marker), it used to hide it.
TEST(Simulator, ARobotsOwnBodyDoesNotHideItsMarker) {
  double corner = std::atan2(0.1905, -0.2675) / kDeg;  // 144.5 degrees, in the target's frame
  for (double seen_from : {corner, -corner, corner - 2, corner + 2, 180.0, 0.0, 90.0}) {
    World w = room();
    w.robots.push_back(pioneer_at({0, 0, 0}));
    // 3 m ahead of the viewer, turned so that the viewer lies `seen_from` degrees off its heading.
    RobotSpec target = pioneer_at({3, 0, std::numbers::pi - seen_from * kDeg});
    target.description.name = "target";
    target.fiducial_return = 4;
    w.robots.push_back(target);
    Simulator sim(w, 1);
    auto seen = sim.robot(0).sense().fiducials;
    ASSERT_EQ(seen.size(), 1u) << "seen from " << seen_from << " degrees";
    EXPECT_EQ(seen[0].id, 4);
    EXPECT_NEAR(seen[0].range, 3, 1e-9);
  }
}

TEST(Simulator, ObjectsMoveAlongTheirWaypoints) {
  World w = room();
  WorldObject o;
  o.name = "intruder";
  o.shapes = {{{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}}};
  o.motion = Motion{{{0, 0}, {1, 0}, {1, 1}}, 0.5, false};
  w.objects.push_back(o);
  w.robots.push_back(pioneer_at({-5, -5, 0}));
  Simulator sim(w, 1);
  sim.robot(0).wait(3.0);  // 1.5 m along the path
  EXPECT_NEAR(sim.object_pose(0).x, 1.0, 1e-9);
  EXPECT_NEAR(sim.object_pose(0).y, 0.5, 1e-9);
  sim.robot(0).wait(10.0);  // stops at the last waypoint
  EXPECT_NEAR(sim.object_pose(0).y, 1.0, 1e-9);
}

// An intruder at the origin that waits 1.05 s, then walks to (4, 0) at 0.5 m/s.
WorldObject waiting_intruder() {
  WorldObject o;
  o.name = "intruder";
  o.pose = {0, 0, 0};
  o.shapes = {{{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}}};
  o.motion = Motion{{{0, 0}, {4, 0}}, 0.5, false, 1.05};
  return o;
}

TEST(Simulator, AnObjectWithStartAfterWaitsWhereItStandsThenWalks) {
  World w = room();
  w.objects.push_back(waiting_intruder());
  w.robots.push_back(pioneer_at({-5, -5, 0}));
  Simulator sim(w, 1);
  sim.robot(0).wait(1.0);
  EXPECT_EQ(sim.object_pose(0).x, 0);  // still waiting
  sim.step();                          // walks the last 0.05 s of the step
  EXPECT_NEAR(sim.object_pose(0).x, 0.025, 1e-12);
  sim.robot(0).wait(2.0);
  EXPECT_NEAR(sim.object_pose(0).x, 1.025, 1e-9);
  // Without a delay it walks from the start, as before.
  w.objects[0].motion->start_after = 0;
  Simulator now(w, 1);
  now.step();
  EXPECT_NEAR(now.object_pose(0).x, 0.05, 1e-12);
}

// The world back as its file starts it: the robot at its start, the intruder at its pose
// waiting its start_after again and walking as it did the first time; the clock goes on.
TEST(Simulator, AResetWorldStartsOverButItsClockGoesOn) {
  World w = room();
  w.objects.push_back(waiting_intruder());
  w.robots.push_back(instant(pioneer_at({-5, -5, 0})));
  Simulator sim(w, 1);
  sim.robot(0).act({0.5, 0});
  sim.robot(0).wait(3.0);
  ASSERT_GT(sim.object_pose(0).x, 0.5);
  ASSERT_GT(sim.true_pose(0).x, -4);
  double before = sim.time();
  sim.reset_world();
  EXPECT_EQ(sim.time(), before);
  EXPECT_EQ(sim.object_pose(0).x, 0);
  EXPECT_NEAR(sim.true_pose(0).x, -5, 1e-12);
  EXPECT_EQ(sim.robot(0).sense().velocity.linear, 0);
  sim.robot(0).wait(1.0);
  EXPECT_EQ(sim.object_pose(0).x, 0);  // waiting again
  sim.step();
  EXPECT_NEAR(sim.object_pose(0).x, 0.025, 1e-12);
  EXPECT_NEAR(sim.true_pose(0).x, -5, 1e-12) << "its command went with it";
}

TEST(Simulator, OdometryDriftsByTheDrawnErrorButTheTruePoseDoesNot) {
  World w = room();
  w.robots.push_back(instant(pioneer_at({0, 0, 0}, false)));  // odom_error 3 % in x
  Simulator sim(w, 42);
  robot::Robot& r = sim.robot(0);
  r.act({0.5, 0});
  r.wait(4);
  robot::SensorFrame f = r.sense();
  EXPECT_NEAR(f.true_pose->x, 2.0, 1e-3);
  EXPECT_NE(f.odometry.x, f.true_pose->x);
  EXPECT_NEAR(f.odometry.x, 2.0, 2.0 * 0.03 + 1e-3);
}

TEST(Simulator, TheSameSeedGivesTheSameFramesBitForBit) {
  auto run = [](uint64_t seed) {
    World w = room();
    w.robots.push_back(pioneer_at({0, 0, 0}, false));
    Simulator sim(w, seed);
    robot::Robot& r = sim.robot(0);
    std::vector<double> trace;
    for (int i = 0; i < 50; ++i) {
      r.act({0.4, 0.3 * std::sin(i * 0.1)});
      r.wait(0.1);
      robot::SensorFrame f = r.sense();
      trace.insert(trace.end(), {f.odometry.x, f.odometry.y, f.odometry.yaw, f.true_pose->x, f.scans[0].ranges[90]});
    }
    return trace;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

// Robot 0 stands still while robot 1 drives 3 m at 0.4 m/s into its view; robot 0's
// laser after that, having sensed at every step (so reusing its walls) or only then.
std::vector<float> laser_after_one_drove_by(bool sensing_all_along) {
  World w = room();
  w.robots.push_back(pioneer_at({0, 0, 0}));
  w.robots.push_back(instant(pioneer_at({2, -3, 90 * kDeg})));
  w.robots[1].description.name = "r1";
  Simulator sim(w, 1);
  sim.robot(1).act({0.4, 0});
  std::vector<float> first = sim.robot(0).sense().scans[0].ranges;
  for (int i = 0; i < 75; ++i) {
    if (sensing_all_along) sim.robot(0).sense();
    sim.step();
  }
  EXPECT_NEAR(sim.true_pose(1).y, 0, 1e-9);
  std::vector<float> now = sim.robot(0).sense().scans[0].ranges;
  EXPECT_NE(now, first);
  return now;
}

TEST(Simulator, ARobotStandingStillStillSeesTheOnesThatMove) {
  std::vector<float> seen = laser_after_one_drove_by(true);
  EXPECT_EQ(seen, laser_after_one_drove_by(false));
  EXPECT_NEAR(seen[90], (2 - 0.1905) / std::cos(0.5 * 180.0 / 179 * kDeg), 1e-5);  // robot 1's side, ahead
}

// A robot on the move casts its walls only up to the robots near it; once it stands
// still its walls are kept, and they must be the whole walls, not those cut short.
TEST(Simulator, WallsCutShortByANearRobotAreNotKeptOnceThatRobotHasGone) {
  World w = room();
  w.robots.push_back(instant(pioneer_at({0, 0, 0})));
  w.robots.push_back(instant(pioneer_at({1.5, 0, 90 * kDeg})));
  Simulator sim(w, 1);
  sim.robot(0).act({0.2, 0});
  sim.step();  // robot 0 moves: its walls are cast up to robot 1
  float ahead = sim.robot(0).sense().scans.at(0).ranges.at(90);
  EXPECT_LT(ahead, 1.5f);
  sim.robot(0).act({0, 0});
  sim.step();
  EXPECT_EQ(sim.robot(0).sense().scans.at(0).ranges.at(90), ahead);  // standing still
  sim.robot(1).act({0.5, 0});
  for (int i = 0; i < 40; ++i) sim.step();  // robot 1 leaves the beam northwards
  EXPECT_EQ(sim.robot(0).sense().scans.at(0).ranges.at(90), 8.0f);  // the far wall is 9.98 m off
}

TEST(Simulator, ALaserAllAroundSeesARobotBehindAtBothEndsOfItsScan) {
  World w = room();
  w.robots.push_back(pioneer_at({0, 0, 0}));
  w.robots.push_back(pioneer_at({-1.5, 0, 0}));  // right behind: bearing 180 degrees
  w.robots[1].description.name = "r1";
  auto& laser = w.robots[0].description.sensors[0];
  laser.fov = 360 * kDeg, laser.samples = 361;  // beams 0 and 360 both point behind
  Simulator sim(w, 1);
  robot::RangeScan s = sim.robot(0).sense().scans[0];
  double front_of_r1 = 1.5 - 0.1875;
  EXPECT_NEAR(s.ranges[0], front_of_r1, 1e-6);
  EXPECT_NEAR(s.ranges[360], front_of_r1, 1e-6);
  EXPECT_NEAR(s.ranges[1], front_of_r1 / std::cos(1 * kDeg), 1e-6);
  EXPECT_NEAR(s.ranges[359], front_of_r1 / std::cos(1 * kDeg), 1e-6);
}

// Sonars (rangers of one beam each) meet other robots in one pass over them; each beam
// must still read the nearest of wall and robots, for robots near (walls cast up to
// them) and far, and the laser must read as it does without the sonars.
TEST(Simulator, SonarsSeeRobotsNearAndFarWhereTheGeometrySays) {
  World w = room();
  w.robots.push_back(instant(pioneer_at({0, 0, 0})));
  RobotSpec near = pioneer_at({1.2, 0, 90 * kDeg}), far = pioneer_at({0, 3.5, 0});
  near.description.name = "near", far.description.name = "far";
  w.robots.push_back(near), w.robots.push_back(far);
  World without_sonars = w;
  using K = robot::SensorDescription::Kind;
  auto sonar = [](const char* name, Pose2D mount) { return robot::SensorDescription{K::Sonar, name, mount, 0.0, 5.0, 15 * kDeg, 1}; };
  auto& sensors = w.robots[0].description.sensors;
  sensors.push_back(sonar("ahead", {0.17, 0, 0}));
  sensors.push_back(sonar("left", {0.075, 0.13, 90 * kDeg}));
  sensors.push_back(sonar("behind", {-0.25, 0, 180 * kDeg}));
  sensors.push_back(sonar("right", {0.075, -0.13, -90 * kDeg}));
  Simulator sim(w, 1), plain(without_sonars, 1);
  for (int step = 0; step < 3; ++step) {  // moving, then standing still
    double x = sim.true_pose(0).x;
    robot::SensorFrame f = sim.robot(0).sense();
    ASSERT_EQ(f.scans.size(), 5u);
    EXPECT_NEAR(f.scans[1].ranges[0], 1.2 - 0.1905 - (x + 0.17), 1e-6);  // near's flank, 1.2 m ahead
    EXPECT_NEAR(f.scans[2].ranges[0], 3.5 - 0.1905 - 0.13, 1e-6);       // far's flank, 3.5 m to the left
    EXPECT_EQ(f.scans[3].ranges[0], 5.0f);                               // the walls are 9.7 m off
    EXPECT_EQ(f.scans[4].ranges[0], 5.0f);
    EXPECT_EQ(f.scans[0].ranges, plain.robot(0).sense().scans[0].ranges);
    float speed = step == 0 ? 0.1f : 0.0f;
    sim.robot(0).act({speed, 0}), plain.robot(0).act({speed, 0});
    sim.step(), plain.step();
  }
}

// The ray-segment test as it was until Dec 15 2026 (both quotients divided out and
// compared), to check that deciding by the numerators decides alike.
std::optional<double> ray_hits_segment_as_before(Point2D o, double dx, double dy, Point2D a, Point2D b) {
  double ex = b.x - a.x, ey = b.y - a.y;
  double den = dx * ey - dy * ex;
  if (std::abs(den) < 1e-15) return std::nullopt;
  double t_num = (a.x - o.x) * ey - (a.y - o.y) * ex, u_num = (a.x - o.x) * dy - (a.y - o.y) * dx;
  auto below_0 = [den](double num) { return (num < 0) != (den < 0) && std::abs(num) > 1e-280; };
  if (below_0(t_num) || below_0(u_num) || ((u_num < 0) == (den < 0) && std::abs(u_num) > std::abs(den) * (1 + 1e-12)))
    return std::nullopt;
  double t = t_num / den, u = u_num / den;
  if (t < 0 || u < 0 || u > 1) return std::nullopt;
  return t;
}

std::optional<uint64_t> bits(std::optional<double> t) {
  return t ? std::optional<uint64_t>(std::bit_cast<uint64_t>(*t)) : std::nullopt;
}

// A polygon's edges seen once from a scan's origin give every beam the hit it gets
// alone, to the bit, and that is the hit the test gave before its rewriting (but for
// rays through a corner, where rounding may decide either way); rays through vertices
// and along edges included.
TEST(Simulator, EdgesSeenOnceFromTheSensorGiveEachBeamItsOwnHitToTheBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-3, 3), angle(-std::numbers::pi, std::numbers::pi);
  int hits = 0;
  for (int shape = 0; shape < 200; ++shape) {
    std::vector<Point2D> poly;
    for (int k = 0; k < 3 + shape % 4; ++k) poly.push_back({coord(rng), coord(rng)});
    Point2D o = shape % 5 == 0 ? poly[0] : Point2D{coord(rng), coord(rng)};
    SegmentSeen seen[8];
    size_t edges = polygon_seen(o, poly, seen);
    for (int beam = 0; beam < 200; ++beam) {
      double a = beam < 100 ? angle(rng) : std::atan2(poly[beam % poly.size()].y - o.y, poly[beam % poly.size()].x - o.x);
      double dx = std::cos(a), dy = std::sin(a);
      auto alone = ray_hits_polygon(o, dx, dy, poly);
      ASSERT_EQ(bits(ray_hits_segments(seen, edges, dx, dy)), bits(alone));
      std::optional<double> before;
      for (size_t i = 0; i < poly.size(); ++i)
        if (auto t = ray_hits_segment_as_before(o, dx, dy, poly[i], poly[(i + 1) % poly.size()]); t && (!before || *t < *before))
          before = t;
      hits += alone.has_value();
      double corner = 1e9;
      for (Point2D v : poly) corner = std::min(corner, std::abs((v.x - o.x) * dy - (v.y - o.y) * dx));
      if (corner < 1e-9) continue;
      ASSERT_EQ(alone.has_value(), before.has_value());
      if (alone) {
        ASSERT_EQ(*alone, *before);
      }
    }
  }
  EXPECT_GT(hits, 5000);  // many rays hit, many miss
  EXPECT_LT(hits, 35000);
}

TEST(Geometry, AConvexPolygonsOrientationAndAnyOtherPolygonsNone) {
  std::vector<Point2D> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_EQ(convex_orientation(square), 1);
  EXPECT_EQ(convex_orientation({square.rbegin(), square.rend()}), -1);
  EXPECT_EQ(convex_orientation({{0, 0}, {2, 0}, {1, 0.5}, {2, 2}, {0, 2}}), 0);  // a notch
  EXPECT_EQ(convex_orientation({{0, 0}, {1, 0}, {2, 0}, {2, 1}}), 1);            // a straight angle
  EXPECT_EQ(convex_orientation({{0, 0}, {1, 1}}), 0);
}

// The edges a convex polygon turns toward the sensor hold every beam's nearest hit:
// shapes of either orientation, seen from outside (the entry: the same hit, nearly
// always to the bit), from on an edge and from inside (every edge: the exit); rays
// aimed at corners included.
TEST(Geometry, TheEdgesFacingTheSensorHoldEveryBeamsNearestHit) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0, 1), angle(-std::numbers::pi, std::numbers::pi);
  int rays = 0, hits = 0, exact = 0, through_corners = 0;
  for (int shape = 0; shape < 300; ++shape) {
    int n = 3 + shape % 6;  // a regular-ish n-gon, stretched and turned, either way round
    double sx = 0.2 + unit(rng), sy = 0.2 + unit(rng), turn = angle(rng), cx = angle(rng), cy = angle(rng);
    std::vector<Point2D> poly;
    for (int k = 0; k < n; ++k) {
      double a = 2 * std::numbers::pi * (k + 0.3 * unit(rng)) / n * (shape % 2 ? 1 : -1);
      double x = sx * std::cos(a), y = sy * std::sin(a);
      poly.push_back({cx + x * std::cos(turn) - y * std::sin(turn), cy + x * std::sin(turn) + y * std::cos(turn)});
    }
    double orientation = convex_orientation(poly);
    ASSERT_EQ(orientation, shape % 2 ? 1 : -1);
    Point2D o = shape % 7 == 0   ? Point2D{cx, cy}  // inside
                : shape % 7 == 1 ? Point2D{(poly[0].x + poly[1].x) / 2, (poly[0].y + poly[1].y) / 2}
                                 : Point2D{cx + 4 * angle(rng), cy + 4 * angle(rng)};
    SegmentSeen faces[8];
    size_t count = polygon_faces(o, poly, orientation, faces);
    ASSERT_GE(count, 1u);
    for (int beam = 0; beam < 100; ++beam, ++rays) {
      Point2D toward = beam % 2 ? poly[beam % n] : Point2D{cx, cy};
      double a = beam < 50 ? angle(rng) : std::atan2(toward.y - o.y, toward.x - o.x);
      double dx = std::cos(a), dy = std::sin(a);
      auto all = ray_hits_polygon(o, dx, dy, poly), facing = ray_hits_segments(faces, count, dx, dy);
      // A ray through a corner may slip between the corner's two edges by rounding: the
      // test of every edge then finds the exit, or nothing, and the faces nothing, or
      // another corner. Those rays are counted, not compared.
      double corner = 1e9;
      for (Point2D v : poly) corner = std::min(corner, std::abs((v.x - o.x) * dy - (v.y - o.y) * dx));
      if (corner < 1e-9) {
        ++through_corners;
        continue;
      }
      ASSERT_EQ(all.has_value(), facing.has_value()) << shape << " " << beam;
      if (!all) continue;
      ++hits;
      ASSERT_NEAR(*facing, *all, 1e-12 * (1 + *all));
      exact += *facing == *all;
    }
  }
  EXPECT_GT(hits, rays / 3);
  EXPECT_GT(exact, hits * 99 / 100);
  EXPECT_LT(through_corners, rays / 3);
}

// A robot at the centre of the room, its laser's ranges against the wall ahead: over
// `steps` scans, each reading less the exact one.
std::vector<double> range_errors(robot::SensorDescription::RangeNoise noise, uint64_t seed, int steps) {
  World w = room(0.02);
  w.robots.push_back(pioneer_at({0, 0, 0}));
  w.robots[0].description.sensors[0].noise = noise;
  Simulator sim(w, seed);
  std::vector<double> errors;
  for (int i = 0; i < steps; ++i) {
    robot::RangeScan s = sim.robot(0).sense().scans[0];
    for (size_t k = 60; k < 120; ++k) {  // within 30 degrees of ahead, 9.98 m / cos(b) away
      double b = s.angle_min + static_cast<double>(k) * s.angle_increment;
      errors.push_back(s.ranges[k] - std::min(8.0, 9.98 / std::cos(b)));
    }
    sim.step();
  }
  return errors;
}

double mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

double deviation(const std::vector<double>& v) {
  double m = mean(v), sum = 0;
  for (double x : v) sum += (x - m) * (x - m);
  return std::sqrt(sum / static_cast<double>(v.size() - 1));
}

TEST(Simulator, RangesAreExactWithoutNoiseWhateverTheSeed) {
  EXPECT_EQ(range_errors({}, 1, 3), range_errors({}, 99, 3));
  for (double e : range_errors({}, 1, 3)) EXPECT_NEAR(e, 0, 1e-6);
}

TEST(Simulator, ConstantRangeNoiseIsGaussianOfTheGivenVariance) {
  // The wall ahead is at 9.98 m, beyond the laser's 8 m: bring the laser's reach out.
  World w = room(0.02);
  w.robots.push_back(pioneer_at({0, 0, 0}));
  auto& laser = w.robots[0].description.sensors[0];
  laser.range_max = 20;
  laser.noise.constant = 0.0004;  // sigma 2 cm
  Simulator sim(w, 7);
  std::vector<double> errors;
  for (int i = 0; i < 200; ++i) {
    robot::RangeScan s = sim.robot(0).sense().scans[0];
    for (size_t k = 60; k < 120; ++k) {
      double b = s.angle_min + static_cast<double>(k) * s.angle_increment;
      errors.push_back(s.ranges[k] - 9.98 / std::cos(b));
    }
    sim.step();
  }
  ASSERT_EQ(errors.size(), 12000u);
  EXPECT_NEAR(mean(errors), 0, 3 * 0.02 / std::sqrt(12000.0));
  EXPECT_NEAR(deviation(errors), 0.02, 0.02 * 0.05);
  int beyond_two_sigma = 0;
  for (double e : errors) beyond_two_sigma += std::abs(e) > 0.04;
  EXPECT_NEAR(beyond_two_sigma / 12000.0, 0.0455, 0.01);  // as a Gaussian's tails
}

TEST(Simulator, ProportionalRangeNoiseIsUniformWithinTheFraction) {
  World w = room(0.02);
  w.robots.push_back(pioneer_at({0, 0, 0}));
  auto& laser = w.robots[0].description.sensors[0];
  laser.range_max = 20;
  laser.noise.proportional = 0.01;
  Simulator sim(w, 7);
  std::vector<double> fractions;
  for (int i = 0; i < 200; ++i) {
    robot::RangeScan s = sim.robot(0).sense().scans[0];
    for (size_t k = 60; k < 120; ++k) {
      double b = s.angle_min + static_cast<double>(k) * s.angle_increment, exact = 9.98 / std::cos(b);
      fractions.push_back((s.ranges[k] - exact) / exact);
    }
    sim.step();
  }
  for (double f : fractions) ASSERT_LE(std::abs(f), 0.01 + 1e-6);
  EXPECT_NEAR(mean(fractions), 0, 3 * 0.01 / std::sqrt(3 * 12000.0));
  EXPECT_NEAR(deviation(fractions), 0.01 / std::sqrt(3.0), 0.01 / std::sqrt(3.0) * 0.03);  // uniform's
}

TEST(Simulator, NoiseSparesReadingsThatHitNothingAndStaysWithinTheRange) {
  // Within 8 m nothing is hit ahead (the wall is at 9.98 m): those readings stay 8 m.
  for (double e : range_errors({0.01, 0.05, 0}, 3, 5)) EXPECT_EQ(e, 0);
  World w = room(0.02);
  w.robots.push_back(pioneer_at({9.5, 0, 0}));  // 0.48 m from the wall ahead
  w.robots[0].description.sensors[0].noise = {0.04, 0, 0};  // sigma 20 cm
  w.robots[0].description.sensors[0].range_min = 0.3;
  Simulator sim(w, 3);
  for (int i = 0; i < 50; ++i, sim.step()) {
    robot::SensorFrame f = sim.robot(0).sense();
    for (float r : f.scans[0].ranges) EXPECT_TRUE(r >= 0.3f && r <= 8.0f) << r;
  }
}

TEST(Simulator, NoisyFramesAreTheSameForTheSameSeedAndSenseAlikeWithinAStep) {
  robot::SensorDescription::RangeNoise noise{0.0001, 0.005, 0.5 * kDeg};
  World w = room();
  w.robots.push_back(pioneer_at({0, 0, 0}));
  w.robots.push_back(pioneer_at({-3, 2, 0}));
  w.robots[1].description.name = "r1";
  for (auto& r : w.robots) r.description.sensors[0].noise = noise;
  auto run = [&](uint64_t seed) {
    Simulator sim(w, seed);
    sim.robot(0).act({0.3, 0.1});
    std::vector<float> trace;
    for (int i = 0; i < 20; ++i) {
      auto again = sim.robot(1).sense().scans[0].ranges;  // sensing first or twice changes nothing
      auto a = sim.robot(0).sense().scans[0].ranges, b = sim.robot(1).sense().scans[0].ranges;
      EXPECT_EQ(again, b);
      trace.insert(trace.end(), a.begin(), a.end());
      trace.insert(trace.end(), b.begin(), b.end());
      sim.step();
    }
    return trace;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(Simulator, BearingNoiseMovesTheBeamsOfARobotStandingStill) {
  World w = room(0.02);
  w.robots.push_back(pioneer_at({0, 0, 0}));
  auto& laser = w.robots[0].description.sensors[0];
  laser.range_max = 20;
  laser.noise.angular = 1;  // radians; Stage's: half of that times the spacing, either way
  Simulator sim(w, 2);
  robot::RangeScan first = sim.robot(0).sense().scans[0];
  sim.step();
  robot::RangeScan second = sim.robot(0).sense().scans[0];
  EXPECT_NE(first.ranges, second.ranges);
  for (size_t k = 60; k < 120; ++k) {  // the wall at 9.98 m, seen off by up to half a degree
    double b = first.angle_min + static_cast<double>(k) * first.angle_increment, spread = 0.5 * first.angle_increment;
    double lo = 9.98 / std::cos(std::abs(b) < spread ? 0 : std::abs(b) - spread), hi = 9.98 / std::cos(std::abs(b) + spread);
    EXPECT_TRUE(first.ranges[k] >= lo - 1e-4 && first.ranges[k] <= hi + 1e-4) << k << ": " << first.ranges[k];
  }
}

// ---- sensing on several threads ----

// A crowd in the room that keeps the threads busy: 30 Pioneers 1 m apart, each with its
// laser (range and bearing noise), two sonars and its fiducial finder, and a marker on
// its back; a box walking across them; a pillar.
World crowd(unsigned threads, unsigned max_lanes = 8) {
  World w = room();
  w.threads = threads;
  w.max_lanes = max_lanes;
  using K = robot::SensorDescription::Kind;
  for (int row = 0; row < 5; ++row)
    for (int col = 0; col < 6; ++col) {
      RobotSpec r = pioneer_at({-3 + col * 1.0, -2.5 + row * 1.0, (row * 6 + col) * 37 * kDeg}, false);
      r.description.name = "r" + std::to_string(row * 6 + col);
      r.description.sensors[0].noise = {0.0001, 0.005, 0.25 * kDeg};
      r.description.sensors.push_back({K::Sonar, "ahead", {0.17, 0, 0}, 0.0, 5.0, 15 * kDeg, 1});
      r.description.sensors.push_back({K::Sonar, "behind", {-0.25, 0, 180 * kDeg}, 0.0, 5.0, 15 * kDeg, 1});
      r.fiducial_return = row * 6 + col + 1;
      w.robots.push_back(r);
    }
  WorldObject box;
  box.name = "box";
  box.pose = {-4, 0, 0};
  box.shapes = {{{-0.2, -0.2}, {0.2, -0.2}, {0.2, 0.2}, {-0.2, 0.2}}};
  box.fiducial_return = 99;
  box.motion = Motion{{{-4, 0}, {4, 0.2}}, 0.4, true};
  w.objects.push_back(box);
  for (int y = 150; y < 160; ++y)
    for (int x = 290; x < 300; ++x) w.grid.set_occupied(x, y, true);  // a pillar at (4.5, -2.5)
  return w;
}

// Ahead while the laser sees 0.6 m free, else turn to the freer side; backing off after
// a collision: the paths follow the readings, so any difference shows in every later frame.
robot::Velocity wander(const robot::SensorFrame& f) {
  if (f.stalled) return {-0.2, 0.5};
  const std::vector<float>& r = f.scans.at(0).ranges;
  float ahead = 8, right = 0, left = 0;
  for (size_t k = 0; k < r.size(); ++k) {
    if (k > r.size() / 3 && k < 2 * r.size() / 3) ahead = std::min(ahead, r[k]);
    (k < r.size() / 2 ? right : left) += r[k];
  }
  return ahead < 0.6f ? robot::Velocity{0, left > right ? 0.8 : -0.8} : robot::Velocity{0.4, 0.1};
}

// Every frame of the crowd wandering for `steps` steps, as bits, and where each robot
// ended; robots sense in `order` (each once a step, the ones in `twice` again after), on
// every step but those that `unsensed` picks (none sense then; the commands stay).
struct CrowdRun {
  std::vector<uint64_t> bits;
  size_t collisions = 0;
};

CrowdRun run_crowd(unsigned threads, int steps, const std::vector<size_t>& order, const std::vector<size_t>& twice = {},
                   bool (*unsensed)(int step) = nullptr, unsigned max_lanes = 8) {
  Simulator sim(crowd(threads, max_lanes), 11);
  EXPECT_EQ(sim.threads(), threads);
  CrowdRun run;
  auto keep = [&](const robot::SensorFrame& f) {
    for (const auto& scan : f.scans)
      for (float range : scan.ranges) run.bits.push_back(std::bit_cast<uint32_t>(range));
    for (const auto& d : f.fiducials)
      run.bits.insert(run.bits.end(), {static_cast<uint64_t>(d.id), std::bit_cast<uint64_t>(d.range), std::bit_cast<uint64_t>(d.bearing)});
    run.bits.insert(run.bits.end(), {std::bit_cast<uint64_t>(f.odometry.x), std::bit_cast<uint64_t>(f.odometry.yaw),
                                     static_cast<uint64_t>(f.bumpers.front | f.bumpers.back << 1 | f.stalled << 2)});
  };
  for (int step = 0; step < steps; ++step) {
    if (unsensed && unsensed(step)) {
      sim.step();
      continue;
    }
    for (size_t i : order) {
      robot::SensorFrame f = sim.robot(i).sense();
      keep(f);
      sim.robot(i).act(wander(f));
    }
    for (size_t i : twice) keep(sim.robot(i).sense());
    sim.step();
  }
  for (size_t i = 0; i < sim.robot_count(); ++i)
    run.bits.insert(run.bits.end(), {std::bit_cast<uint64_t>(sim.true_pose(i).x), std::bit_cast<uint64_t>(sim.true_pose(i).y)});
  run.collisions = sim.collisions().size();
  return run;
}

std::vector<size_t> all_robots(size_t n) {
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  return order;
}

TEST(SimulatorThreads, FramesAreTheSameBitForBitOnOneTwoAndFourThreads) {
  CrowdRun one = run_crowd(1, 80, all_robots(30));
  EXPECT_GT(one.collisions, 0u);  // a crowd that meets: robots against robots, walls cut short
  for (unsigned threads : {2u, 4u}) {
    CrowdRun many = run_crowd(threads, 80, all_robots(30));
    EXPECT_EQ(many.collisions, one.collisions) << threads;
    EXPECT_TRUE(many.bits == one.bits) << threads << " threads sensed otherwise";
  }
}

// Sensing by vector lanes (AVX-512's eight, AVX2's four, where the CPU has them: the ray
// caster's walk, the laser's footprint tests, the sonars' circles) or by plain code gives
// a wandering crowd the same frames, bit for bit, on one thread and on two.
TEST(Simulator, FramesAreTheSameBitForBitWhateverTheVectorLanes) {
  RecordProperty("vector_lanes", wide_lanes_available()     ? "AVX-512 and AVX2"
                                 : vector_lanes_available() ? "AVX2"
                                                            : "none: scalar only");
  for (unsigned threads : {1u, 2u}) {
    CrowdRun plain = run_crowd(threads, 60, all_robots(30), {}, nullptr, 1);
    EXPECT_GT(plain.collisions, 0u);
    for (unsigned lanes : {4u, 8u}) {
      CrowdRun vector = run_crowd(threads, 60, all_robots(30), {}, nullptr, lanes);
      EXPECT_EQ(vector.collisions, plain.collisions) << lanes << " lanes, " << threads << " threads";
      EXPECT_TRUE(vector.bits == plain.bits) << lanes << " lanes, " << threads << " threads sensed otherwise";
    }
  }
}

// With several threads all robots are seen at the step's first sense(), whoever asks:
// in another order, some twice, and one robot alone must sense as on one thread.
TEST(SimulatorThreads, ARobotSensesTheSameWhicheverAsksFirstAndHowOften) {
  std::vector<size_t> backwards = all_robots(30);
  std::reverse(backwards.begin(), backwards.end());
  CrowdRun one = run_crowd(1, 30, backwards, {3, 17}), three = run_crowd(3, 30, backwards, {3, 17});
  EXPECT_TRUE(one.bits == three.bits);
  CrowdRun alone = run_crowd(1, 30, {12}), alone_on_two = run_crowd(2, 30, {12});
  EXPECT_TRUE(alone.bits == alone_on_two.bits);
}

// Once a step whose robots sensed is over, the next step's readings are found in the
// background: steps stepped without sensing (whose readings are then found for nothing,
// or not at all) leave every later frame as it is on one thread.
TEST(SimulatorThreads, StepsWithoutSensingBetweenSensedOnesChangeNothing) {
  auto unsensed = [](int step) { return step % 5 == 2 || step % 5 == 3 || step % 7 == 6; };
  CrowdRun one = run_crowd(1, 60, all_robots(30), {}, unsensed);
  EXPECT_GT(one.collisions, 0u);
  for (unsigned threads : {2u, 3u}) {
    CrowdRun many = run_crowd(threads, 60, all_robots(30), {}, unsensed);
    EXPECT_TRUE(many.bits == one.bits) << threads << " threads sensed otherwise";
  }
}

// Every beam of every robot, seen the slow way: each ray on its own against the walls
// (the ray caster), the objects and every other robot's footprint where it stands.
float reference_range(const Simulator& sim, const World& w, const RayCaster& walls, size_t self,
                      const robot::SensorDescription& s, int k) {
  Pose2D at = compose(sim.true_pose(self), s.mount);
  int n = std::max(1, s.samples);
  double a = at.yaw + (n > 1 ? -s.fov / 2 + k * (s.fov / (n - 1)) : 0), dx = std::cos(a), dy = std::sin(a);
  double best = walls.cast(at.x, at.y, dx, dy, s.range_max);
  auto nearer = [&](const std::vector<Point2D>& shape) {
    if (auto t = ray_hits_polygon({at.x, at.y}, dx, dy, shape); t && *t < best) best = *t;
  };
  for (size_t o = 0; o < w.objects.size(); ++o)
    for (const auto& shape : w.objects[o].shapes) nearer(transform(sim.object_pose(o), shape));
  for (size_t j = 0; j < sim.robot_count(); ++j)
    if (j != self) nearer(transform(sim.true_pose(j), w.robots[j].description.footprint));
  return static_cast<float>(std::max(best, s.range_min));
}

// The fast scan (walls cut at near robots, kept while a robot stands, beams turned with
// the robot, edges seen once, robots culled by bearing) against the slow one, in a crowd
// that meets, on the move and standing: every reading within a micrometre.
TEST(Simulator, EveryReadingOfACrowdIsWhatEachRayAloneSees) {
  World w = crowd(1);
  for (auto& r : w.robots)
    for (auto& s : r.description.sensors) s.noise = {};
  const World reference = w;
  RayCaster walls(reference.grid);
  Simulator sim(w, 5);
  size_t readings = 0, exact = 0;
  for (int step = 0; step < 60; ++step) {
    for (size_t i = 0; i < sim.robot_count(); ++i) {
      robot::SensorFrame f = sim.robot(i).sense();
      size_t scan = 0;
      for (const auto& s : reference.robots[i].description.sensors) {
        if (s.kind != robot::SensorDescription::Kind::Laser && s.kind != robot::SensorDescription::Kind::Sonar) continue;
        const std::vector<float>& ranges = f.scans.at(scan++).ranges;
        for (int k = 0; k < static_cast<int>(ranges.size()); ++k, ++readings) {
          float slow = reference_range(sim, reference, walls, i, s, k);
          ASSERT_NEAR(ranges[k], slow, 1e-6) << "step " << step << ", robot " << i << ", " << s.name << " beam " << k;
          exact += ranges[k] == slow;
        }
      }
      sim.robot(i).act(i % 3 == 0 ? robot::Velocity{0, 0} : wander(f));  // every third stands still
    }
    sim.step();
  }
  EXPECT_EQ(readings, 60u * 30 * 182);
  EXPECT_GT(exact, readings * 99 / 100) << exact << " of " << readings;  // the few others differ in the float's last bit
}

// What a fiducial finder sees, the slow way: every marker in range and view, hidden if a
// wall, an object or another robot (not the target itself) crosses the ray 0.3 m or
// more before it.
std::vector<robot::FiducialDetection> reference_fiducials(const Simulator& sim, const World& w, const RayCaster& walls,
                                                         size_t self, const robot::SensorDescription& s) {
  Pose2D at = compose(sim.true_pose(self), s.mount), me = sim.true_pose(self);
  std::vector<robot::FiducialDetection> out;
  auto consider = [&](Pose2D target, int id, int skip_object, int skip_robot) {
    double dx = target.x - at.x, dy = target.y - at.y, range = std::hypot(dx, dy);
    if (id <= 0 || range > s.range_max || range < 1e-9) return;
    if (std::abs(normalize_angle(std::atan2(dy, dx) - at.yaw)) > s.fov / 2) return;
    double ux = dx / range, uy = dy / range, nearest = walls.cast(at.x, at.y, ux, uy, range);
    auto nearer = [&](const std::vector<Point2D>& shape) {
      if (auto t = ray_hits_polygon({at.x, at.y}, ux, uy, shape); t && *t < nearest) nearest = *t;
    };
    for (size_t o = 0; o < w.objects.size(); ++o)
      if (static_cast<int>(o) != skip_object && w.objects[o].ranger_return)
        for (const auto& shape : w.objects[o].shapes) nearer(transform(sim.object_pose(o), shape));
    for (size_t j = 0; j < sim.robot_count(); ++j)
      if (j != self && static_cast<int>(j) != skip_robot)
        nearer(transform(sim.true_pose(j), w.robots[j].description.footprint));
    if (nearest < range - 0.3) return;
    double rx = target.x - me.x, ry = target.y - me.y;
    out.push_back({range <= s.id_range_max ? id : 0, std::hypot(rx, ry), normalize_angle(std::atan2(ry, rx) - me.yaw)});
  };
  for (size_t o = 0; o < w.objects.size(); ++o)
    consider(sim.object_pose(o), w.objects[o].fiducial_return, static_cast<int>(o), -1);
  for (size_t j = 0; j < sim.robot_count(); ++j)
    if (j != self) consider(sim.true_pose(j), w.robots[j].fiducial_return, -1, static_cast<int>(j));
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.range < b.range; });
  return out;
}

// 25 Pioneers on a 0.7 m lattice, all heading 45 degrees, as the benchmark starts them:
// many markers lie at exactly 90 degrees, on the edge of the field of view.
World lattice(unsigned threads) {
  World w = crowd(threads);
  w.robots.resize(25);
  for (size_t k = 0; k < w.robots.size(); ++k)
    w.robots[k].start = {-2 + 0.7 * static_cast<double>(k % 5), -2 + 0.7 * static_cast<double>(k / 5), 45 * kDeg};
  return w;
}

// The crowd's markers seen through the fast path (robots filed by direction, the field
// of view by a dot product, walls walked last), on one thread and on three, and the
// lattice's, against the slow way: the same detections, every step.
TEST(Simulator, EveryFiducialOfACrowdIsWhatTheSlowWaySees) {
  for (int world = 0; world < 3; ++world) {
    unsigned threads = world == 1 ? 3 : 1;
    World w = world == 2 ? lattice(1) : crowd(threads);
    const World reference = w;
    RayCaster walls(reference.grid);
    Simulator sim(w, 5);
    size_t seen = 0, hidden_or_away = 0;
    for (int step = 0; step < 40; ++step) {
      for (size_t i = 0; i < sim.robot_count(); ++i) {
        robot::SensorFrame f = sim.robot(i).sense();
        auto slow = reference_fiducials(sim, reference, walls, i, reference.robots[i].description.sensors.at(1));
        ASSERT_EQ(f.fiducials.size(), slow.size()) << "step " << step << ", robot " << i;
        for (size_t k = 0; k < slow.size(); ++k) {
          EXPECT_EQ(f.fiducials[k].id, slow[k].id);
          EXPECT_NEAR(f.fiducials[k].range, slow[k].range, 1e-12);
          EXPECT_NEAR(f.fiducials[k].bearing, slow[k].bearing, 1e-12);
        }
        seen += slow.size(), hidden_or_away += reference.robots.size() - slow.size();
        sim.robot(i).act(wander(f));
      }
      sim.step();
    }
    EXPECT_GT(seen, 1000u);            // many markers seen ...
    EXPECT_GT(hidden_or_away, 10000u);  // ... and many more hidden, behind or too far
  }
}

// A frame kept and sensed into again, robot after robot, is what a fresh sense() gives:
// nothing of the robot before stays (its scans, its fiducials, its true pose).
TEST(Simulator, AFrameSensedIntoAgainIsAFreshFrame) {
  World w = room();
  w.robots.push_back(pioneer_at({0, 0, 0}));
  RobotSpec bare = pioneer_at({2, 0, std::numbers::pi});
  bare.description.sensors.resize(1);  // the laser alone: no fiducial finder
  bare.ground_truth = false;
  bare.fiducial_return = 7;
  w.robots.push_back(bare);
  RobotSpec blind = pioneer_at({-2, 1, 0});
  blind.description.sensors.clear();
  w.robots.push_back(blind);
  Simulator sim(w, 3);
  robot::SensorFrame kept;
  for (int step = 0; step < 3; ++step) {
    for (size_t i : {0u, 1u, 2u, 0u}) {
      sim.robot(i).sense_into(kept);
      robot::SensorFrame fresh = sim.robot(i).sense();
      EXPECT_EQ(kept.time, fresh.time);
      EXPECT_EQ(kept.true_pose.has_value(), fresh.true_pose.has_value()) << "robot " << i;
      ASSERT_EQ(kept.scans.size(), fresh.scans.size()) << "robot " << i;
      for (size_t k = 0; k < kept.scans.size(); ++k) {
        EXPECT_EQ(kept.scans[k].sensor, fresh.scans[k].sensor);
        EXPECT_EQ(kept.scans[k].ranges, fresh.scans[k].ranges);
      }
      ASSERT_EQ(kept.fiducials.size(), fresh.fiducials.size()) << "robot " << i;
      for (size_t k = 0; k < kept.fiducials.size(); ++k) EXPECT_EQ(kept.fiducials[k].id, fresh.fiducials[k].id);
    }
    EXPECT_FALSE(sim.robot(0).sense().fiducials.empty());  // robot 0 sees robot 1's marker: the check is not empty
    sim.step();
  }
}

TEST(SimulatorThreads, OneThreadUnlessTheWorldAsksForMore) {
  World w = room();
  w.robots.push_back(pioneer_at({0, 0, 0}));
  EXPECT_EQ(Simulator(w, 1).threads(), 1u);
  w.threads = 0;  // as 1
  EXPECT_EQ(Simulator(w, 1).threads(), 1u);
  w.threads = 3;
  Simulator sim(w, 1);
  EXPECT_EQ(sim.threads(), 3u);
  EXPECT_EQ(sim.robot(0).sense().scans.at(0).ranges.size(), 180u);  // one robot: sensed on the caller's thread
}

}  // namespace
}  // namespace spbd::world
