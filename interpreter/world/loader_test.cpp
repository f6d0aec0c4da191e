// Unit tests of the loader: Stage worlds and spbd's extensions into a World.
#include "spbd/world/loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "spbd/world/simulator.h"

namespace fs = std::filesystem;

namespace spbd::world {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

fs::path shared_worlds() {
  fs::path p = fs::path(__FILE__).parent_path() / ".." / ".." / ".." / "shared" / "stage-worlds";
  return fs::weakly_canonical(p);
}

World built(const std::string& text, WorldDiagnostics& ds) {
  Worldfile f = read_worldfile_text("test.world", text, shared_worlds().string(), ds);
  return build_world(f, ds);
}

TEST(Loader, SimpleWorldHasTheCaveAndTwoPioneersWithTheirSensors) {
  ASSERT_TRUE(fs::exists(shared_worlds() / "simple.world")) << "looked for " << shared_worlds();
  WorldDiagnostics ds;
  auto w = load_world((shared_worlds() / "simple.world").string(), {}, ds);
  ASSERT_TRUE(w.has_value()) << ds.render();
  EXPECT_FALSE(ds.has_errors());
  EXPECT_NEAR(w->step, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(w->grid.resolution(), 0.02);
  EXPECT_NEAR(w->grid.width() * 0.02, 16.0, 0.05);  // the cave is 16 m x 16 m
  EXPECT_GT(w->grid.occupied_count(), 1000u);
  ASSERT_EQ(w->robots.size(), 2u);
  const RobotSpec& r0 = w->robots[0];
  EXPECT_EQ(r0.description.name, "r0");
  EXPECT_NEAR(r0.start.x, -6.946, 1e-9);
  EXPECT_NEAR(r0.start.yaw, 45 * kDeg, 1e-9);
  EXPECT_TRUE(r0.ground_truth);  // localization "gps"
  int sonars = 0, lasers = 0;
  for (const auto& s : r0.description.sensors) {
    sonars += s.kind == robot::SensorDescription::Kind::Sonar;
    if (s.kind == robot::SensorDescription::Kind::Laser) {
      ++lasers;
      EXPECT_EQ(s.samples, 180);
      EXPECT_NEAR(s.fov, 180 * kDeg, 1e-9);
      EXPECT_NEAR(s.range_max, 8.0, 1e-9);
    }
  }
  EXPECT_EQ(sonars, 16);
  EXPECT_EQ(lasers, 1);
  // pioneer.inc: velocity_bounds [-0.5 0.5 0 0 0 0 -90.0 90.0]
  EXPECT_NEAR(r0.description.limits.max_linear, 0.5, 1e-9);
  EXPECT_NEAR(r0.description.limits.max_angular, 90 * kDeg, 1e-9);
}

TEST(Loader, EveryStageWorldOfTheCorpusBuildsOrSaysWhy) {
  for (const char* name : {"simple.world", "everything.world", "uoa_robotics_lab.world"}) {
    WorldDiagnostics ds;
    auto w = load_world((shared_worlds() / name).string(), {}, ds);
    ASSERT_TRUE(w.has_value()) << name << "\n" << ds.render();
    EXPECT_FALSE(w->robots.empty()) << name;
    Simulator sim(std::move(*w), 1);  // and it runs
    for (int i = 0; i < 10; ++i) sim.step();
  }
  // autolab.world includes hokuyo.inc, which the corpus lacks: an error that names it.
  WorldDiagnostics ds;
  EXPECT_FALSE(load_world((shared_worlds() / "autolab.world").string(), {}, ds).has_value());
  EXPECT_NE(ds.render().find("hokuyo.inc"), std::string::npos);
}

TEST(Loader, ObjectsWithFiducialsAndWaypoints) {
  WorldDiagnostics ds;
  World w = built(R"(
define box model ( size [0.5 0.5 0.5] )
box ( name "intruder" pose [1 2 0 90] fiducial_return 7 color "green"
      waypoints [1 2 5 2 5 5] speed 0.5 repeat 0 )
box ( name "ghost" pose [0 0 0 0] obstacle_return 0 ranger_return -1 )
)", ds);
  ASSERT_FALSE(ds.has_errors()) << ds.render();
  ASSERT_EQ(w.objects.size(), 2u);
  const WorldObject& o = w.objects[0];
  EXPECT_EQ(o.name, "intruder");
  EXPECT_EQ(o.fiducial_return, 7);
  EXPECT_NEAR(o.pose.yaw, 90 * kDeg, 1e-9);
  ASSERT_TRUE(o.motion.has_value());
  EXPECT_EQ(o.motion->waypoints.size(), 3u);
  EXPECT_DOUBLE_EQ(o.motion->speed, 0.5);
  EXPECT_FALSE(o.motion->repeat);
  ASSERT_EQ(o.shapes.size(), 1u);
  EXPECT_NEAR(o.shapes[0][1].x - o.shapes[0][0].x, 0.5, 1e-9);  // a box of its size
  EXPECT_FALSE(w.objects[1].obstacle_return);
  EXPECT_FALSE(w.objects[1].ranger_return);
}

TEST(Loader, RangerNoiseIsStageFourSensorNoiseAndNoneWithoutIt) {
  WorldDiagnostics ds;
  World w = built(R"(
define noisy_sick ranger ( sensor ( range [0 8] fov 180 samples 180 noise [0.0004 0.01 0.5] ) )
define quiet_sonar ranger ( sensor ( range [0 5] fov 15 samples 1 ) )
position ( name "r0" noisy_sick ( ) quiet_sonar ( ) )
)", ds);
  ASSERT_FALSE(ds.has_errors()) << ds.render();
  EXPECT_EQ(ds.render().find("noise"), std::string::npos) << ds.render();  // no warning for it
  ASSERT_EQ(w.robots.size(), 1u);
  const auto& sensors = w.robots[0].description.sensors;
  ASSERT_EQ(sensors.size(), 2u);
  EXPECT_DOUBLE_EQ(sensors[0].noise.constant, 0.0004);
  EXPECT_DOUBLE_EQ(sensors[0].noise.proportional, 0.01);
  EXPECT_NEAR(sensors[0].noise.angular, 0.5 * kDeg, 1e-15);
  EXPECT_FALSE(sensors[1].noise.any());
}

TEST(Loader, APropertySpbdDoesNotSimulateIsReportedOnceWithItsLine) {
  WorldDiagnostics ds;
  built("define thing model ( mass 3 )\nthing ( name \"a\" )\nthing ( name \"b\" )\n", ds);
  std::string r = ds.render();
  EXPECT_EQ(r, "test.world:1:22: warning: spbd does not simulate 'mass'; it is skipped\n"
               "  define thing model ( mass 3 )\n"
               "                       ^\n");
}

TEST(Loader, AMissingBitmapNamesThePathItTried) {
  WorldDiagnostics ds;
  built("model ( name \"map\" bitmap \"no/such.png\" size [10 10 1] )\n", ds);
  EXPECT_TRUE(ds.has_errors());
  EXPECT_NE(ds.render().find("no/such.png"), std::string::npos) << ds.render();
}

TEST(Loader, ARosMapGetsAPioneerAtTheStartGiven) {
  fs::path dir = fs::temp_directory_path() / ("spbd_loader_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "m.pgm", std::ios::binary) << "P5\n4 4\n255\n" << std::string(16, '\xfe');
  std::ofstream(dir / "m.yaml") << "image: m.pgm\nresolution: 0.5\norigin: [-1, -1, 0]\nnegate: 0\n"
                                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  WorldDiagnostics ds;
  LoadOptions opt;
  opt.start = Pose2D{0.5, 0.25, 90 * kDeg};
  auto w = load_world((dir / "m.yaml").string(), opt, ds);
  fs::remove_all(dir);
  ASSERT_TRUE(w.has_value()) << ds.render();
  ASSERT_EQ(w->robots.size(), 1u);
  EXPECT_NEAR(w->robots[0].start.y, 0.25, 1e-12);
  EXPECT_EQ(w->grid.width(), 4);
  EXPECT_EQ(w->robots[0].description.sensors.size(), 2u);  // laser and fiducial finder
}

}  // namespace
}  // namespace spbd::world
