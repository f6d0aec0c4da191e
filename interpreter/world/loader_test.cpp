// Unit tests of the loader: Stage worlds and spbd's extensions into a World.
#include "spbd/world/loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <unistd.h>
#include <vector>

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

// A folder of worldfiles and pictures, removed with the test.
class Folder {
 public:
  Folder() : path_(fs::temp_directory_path() / ("spbd_loader_units_" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name, std::ios::binary) << text;
    return (path_ / name).string();
  }

 private:
  fs::path path_;
};

// A binary greymap from rows of '#' (black) and '.' (white), the top row first.
std::string picture(const std::vector<std::string>& rows) {
  std::string out = "P5\n" + std::to_string(rows[0].size()) + " " + std::to_string(rows.size()) + "\n255\n";
  for (const std::string& row : rows)
    for (char c : row) out += static_cast<char>(c == '#' ? 0 : 255);
  return out;
}

// The grid as rows of '#' (occupied) and '.', its top row first.
std::vector<std::string> drawing(const OccupancyGrid& grid) {
  std::vector<std::string> rows;
  for (int cy = grid.height() - 1; cy >= 0; --cy) {
    std::string row;
    for (int cx = 0; cx < grid.width(); ++cx) row += grid.occupied(cx, cy) ? '#' : '.';
    rows.push_back(row);
  }
  return rows;
}

void expect_near(Pose2D a, Pose2D b, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, 1e-9) << what;
  EXPECT_NEAR(a.y, b.y, 1e-9) << what;
  EXPECT_NEAR(a.yaw, b.yaw, 1e-9) << what;
}

void expect_near(const std::vector<Point2D>& a, const std::vector<Point2D>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) expect_near(Pose2D{a[i].x, a[i].y, 0}, Pose2D{b[i].x, b[i].y, 0}, what);
}

void expect_same_grid(const OccupancyGrid& a, const OccupancyGrid& b) {
  EXPECT_DOUBLE_EQ(a.resolution(), b.resolution());
  EXPECT_NEAR(a.origin_x(), b.origin_x(), 1e-9);
  EXPECT_NEAR(a.origin_y(), b.origin_y(), 1e-9);
  EXPECT_EQ(drawing(a), drawing(b));
}

void expect_same_robot(const RobotSpec& a, const RobotSpec& b) {
  const robot::RobotDescription &da = a.description, &db = b.description;
  EXPECT_EQ(da.name, db.name);
  expect_near(a.start, b.start, da.name + " start");
  expect_near(da.footprint, db.footprint, da.name + " footprint");
  EXPECT_NEAR(da.radius, db.radius, 1e-9);
  EXPECT_NEAR(da.limits.max_linear, db.limits.max_linear, 1e-9);
  EXPECT_NEAR(da.limits.max_angular, db.limits.max_angular, 1e-9);
  EXPECT_NEAR(da.limits.max_linear_accel, db.limits.max_linear_accel, 1e-9);
  EXPECT_NEAR(da.limits.max_angular_accel, db.limits.max_angular_accel, 1e-9);
  ASSERT_EQ(da.sensors.size(), db.sensors.size());
  for (size_t i = 0; i < da.sensors.size(); ++i) {
    const robot::SensorDescription &sa = da.sensors[i], &sb = db.sensors[i];
    EXPECT_EQ(sa.name, sb.name);
    EXPECT_EQ(sa.kind, sb.kind) << sa.name;
    EXPECT_EQ(sa.samples, sb.samples) << sa.name;
    expect_near(sa.mount, sb.mount, sa.name + " mount");
    EXPECT_NEAR(sa.range_min, sb.range_min, 1e-9) << sa.name;
    EXPECT_NEAR(sa.range_max, sb.range_max, 1e-9) << sa.name;
    EXPECT_NEAR(sa.fov, sb.fov, 1e-9) << sa.name;
    EXPECT_NEAR(sa.id_range_max, sb.id_range_max, 1e-9) << sa.name;
  }
}

void expect_same_object(const WorldObject& a, const WorldObject& b) {
  EXPECT_EQ(a.name, b.name);
  expect_near(a.pose, b.pose, a.name + " pose");
  ASSERT_EQ(a.shapes.size(), b.shapes.size());
  for (size_t i = 0; i < a.shapes.size(); ++i) expect_near(a.shapes[i], b.shapes[i], a.name + " shape");
  EXPECT_EQ(a.fiducial_return, b.fiducial_return);
  ASSERT_EQ(a.motion.has_value(), b.motion.has_value());
  if (!a.motion) return;
  expect_near(a.motion->waypoints, b.motion->waypoints, a.name + " waypoints");
  EXPECT_NEAR(a.motion->speed, b.motion->speed, 1e-9);
}

void expect_same_world(const World& a, const World& b) {
  EXPECT_DOUBLE_EQ(a.step, b.step);
  expect_same_grid(a.grid, b.grid);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (size_t i = 0; i < a.robots.size(); ++i) expect_same_robot(a.robots[i], b.robots[i]);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) expect_same_object(a.objects[i], b.objects[i]);
}

// One lab, a robot and a moving box, written in Stage's default units (spelt out)...
constexpr const char* kLabInMetresAndDegrees = R"(
unit_length "m"
unit_angle "degrees"
resolution 0.05
interval_sim 50
define bot position (
  size [0.4 0.3 0.2]
  origin [-0.05 0 0 0]
  block ( points 3 point[0] [0 0] point[1] [1 0] point[2] [0.5 1] )
  velocity_bounds [-0.6 0.6 0 0 0 0 -120 120]
  acceleration_bounds [-1.5 1.5 0 0 0 0 -200 200]
  ranger ( sensor ( pose [0.1 0 0 0] range [0.02 4.5] fov 240 samples 240 ) )
  ranger ( pose [0 0.1 0 90] sensor ( view [0.1 3 30] ) )
  fiducial ( pose [0.05 0 0 0] range_min 0.2 range_max 6 range_max_id 3 fov 120 )
)
model ( name "lab" bitmap "lab.pgm" size [6 4 1] pose [1 0.5 0 30] boundary 1 )
bot ( name "r0" pose [1.25 -0.75 0 135] )
model ( name "box" size [0.5 0.25 0.5] pose [-1 1 0 -45] fiducial_return 3
        waypoints [-1 1 2 1 2 -1] speed 0.25 )
)";

// ...and in centimetres and radians. The grid's resolution stays in metres, as in Stage.
constexpr const char* kLabInCentimetresAndRadians = R"(
unit_length "cm"
unit_angle "radians"
resolution 0.05
interval_sim 50
define bot position (
  size [40 30 20]
  origin [-5 0 0 0]
  block ( points 3 point[0] [0 0] point[1] [100 0] point[2] [50 100] )
  velocity_bounds [-60 60 0 0 0 0 -2.0943951023931953 2.0943951023931953]
  acceleration_bounds [-150 150 0 0 0 0 -3.490658503988659 3.490658503988659]
  ranger ( sensor ( pose [10 0 0 0] range [2 450] fov 4.1887902047863905 samples 240 ) )
  ranger ( pose [0 10 0 1.5707963267948966] sensor ( view [10 300 0.5235987755982988] ) )
  fiducial ( pose [5 0 0 0] range_min 20 range_max 600 range_max_id 300 fov 2.0943951023931953 )
)
model ( name "lab" bitmap "lab.pgm" size [600 400 100] pose [100 50 0 0.5235987755982988] boundary 1 )
bot ( name "r0" pose [125 -75 0 2.356194490192345] )
model ( name "box" size [50 25 50] pose [-100 100 0 -0.7853981633974483] fiducial_return 3
        waypoints [-100 100 200 100 200 -100] speed 25 )
)";

const std::vector<std::string> kLabPicture = {"############", "#....#.....#", "#....#.....#", "#..........#",
                                              "#.......####", "#..........#", "#..........#", "############"};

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

TEST(Loader, EveryStageWorldOfTheCorpusBuildsAndRuns) {
  for (const char* name : {"simple.world", "everything.world", "uoa_robotics_lab.world", "autolab.world"}) {
    WorldDiagnostics ds;
    auto w = load_world((shared_worlds() / name).string(), {}, ds);
    ASSERT_TRUE(w.has_value()) << name << "\n" << ds.render();
    EXPECT_FALSE(ds.has_errors()) << name << "\n" << ds.render();
    EXPECT_FALSE(w->robots.empty()) << name;
    Simulator sim(std::move(*w), 1);  // and it runs
    for (int i = 0; i < 10; ++i) sim.step();
  }
}

// autolab.world's robots are chatterboxes (chatterbox.inc) with a hokuyolaser each
// (hokuyo.inc): a 270-degree, 270-sample laser of 5 m, beside their six IR rangers.
TEST(Loader, AutolabChatterboxesCarryTheirHokuyoLasers) {
  WorldDiagnostics ds;
  auto w = load_world((shared_worlds() / "autolab.world").string(), {}, ds);
  ASSERT_TRUE(w.has_value()) << ds.render();
  ASSERT_FALSE(w->robots.empty());
  for (const auto& r : w->robots) {
    const robot::SensorDescription* hokuyo = nullptr;
    for (const auto& s : r.description.sensors)
      if (s.kind == robot::SensorDescription::Kind::Laser && s.samples == 270) hokuyo = &s;
    ASSERT_NE(hokuyo, nullptr) << r.description.name << " has no hokuyo laser";
    EXPECT_NEAR(hokuyo->fov, 270 * kDeg, 1e-9) << r.description.name;
    EXPECT_NEAR(hokuyo->range_max, 5.0, 1e-9) << r.description.name;
  }
  Simulator sim(std::move(*w), 1);
  sim.step();
  robot::SensorFrame f = sim.robot(0).sense();
  bool scanned = false;
  for (const auto& scan : f.scans) scanned = scanned || scan.ranges.size() == 270;
  EXPECT_TRUE(scanned) << "the first robot's hokuyo gave no scan of 270 ranges";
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

TEST(Loader, AWorldInCentimetresAndRadiansIsTheSameWorldAsInMetresAndDegrees) {
  Folder folder;
  folder.write("lab.pgm", picture(kLabPicture));
  WorldDiagnostics ds;
  auto metres = load_world(folder.write("metres.world", kLabInMetresAndDegrees), {}, ds);
  auto centimetres = load_world(folder.write("centimetres.world", kLabInCentimetresAndRadians), {}, ds);
  ASSERT_TRUE(metres && centimetres) << ds.render();
  expect_same_world(*metres, *centimetres);
  // And the values are those the metre file says, so that both are not wrong alike.
  EXPECT_DOUBLE_EQ(metres->grid.resolution(), 0.05);
  ASSERT_EQ(centimetres->robots.size(), 1u);
  const RobotSpec& r0 = centimetres->robots[0];
  expect_near(r0.start, {1.25, -0.75, 135 * kDeg}, "start");
  EXPECT_NEAR(r0.description.footprint[0].x, 0.15, 1e-9);  // half of 40 cm, less the 5 cm origin
  EXPECT_NEAR(r0.description.limits.max_linear, 0.6, 1e-9);
  EXPECT_NEAR(r0.description.limits.max_angular, 120 * kDeg, 1e-9);
  EXPECT_NEAR(r0.description.limits.max_angular_accel, 200 * kDeg, 1e-9);
  ASSERT_EQ(r0.description.sensors.size(), 3u);
  EXPECT_NEAR(r0.description.sensors[0].range_max, 4.5, 1e-9);
  EXPECT_NEAR(r0.description.sensors[0].fov, 240 * kDeg, 1e-9);
  expect_near(r0.description.sensors[1].mount, {0, 0.1, 90 * kDeg}, "sonar mount");
  EXPECT_NEAR(r0.description.sensors[1].range_max, 3, 1e-9);
  EXPECT_NEAR(r0.description.sensors[2].id_range_max, 3, 1e-9);
  ASSERT_EQ(centimetres->objects.size(), 1u);
  EXPECT_NEAR(centimetres->objects[0].shapes[0][1].x - centimetres->objects[0].shapes[0][0].x, 0.5, 1e-9);
  EXPECT_NEAR(centimetres->objects[0].motion->waypoints[1].x, 2, 1e-9);
  EXPECT_NEAR(centimetres->objects[0].motion->speed, 0.25, 1e-9);
  EXPECT_GT(centimetres->grid.occupied_count(), 500u);  // the lab's walls, turned
}

TEST(Loader, MillimetresAreAThousandthOfAMetre) {
  WorldDiagnostics ds;
  World w = built("unit_length \"mm\"\nmodel ( name \"m\" size [500 250 100] pose [1500 -250 0 90] )\n", ds);
  ASSERT_FALSE(ds.has_errors()) << ds.render();
  ASSERT_EQ(w.objects.size(), 1u);
  expect_near(w.objects[0].pose, {1.5, -0.25, 90 * kDeg}, "pose");
  EXPECT_NEAR(w.objects[0].shapes[0][2].y - w.objects[0].shapes[0][0].y, 0.25, 1e-9);
}

TEST(Loader, AnUnknownUnitIsAnErrorAtItsValue) {
  WorldDiagnostics ds;
  built("unit_length \"inch\"\nunit_angle \"grad\"\nmodel ( pose [1 2 0 90] )\n", ds);
  EXPECT_EQ(ds.render(),
            "test.world:1:13: error: 'unit_length' takes one of \"m\", \"cm\", \"mm\"; 'inch' is not one\n"
            "  unit_length \"inch\"\n"
            "              ^\n"
            "test.world:2:12: error: 'unit_angle' takes one of \"degrees\", \"radians\"; 'grad' is not one\n"
            "  unit_angle \"grad\"\n"
            "             ^\n");
}

TEST(Loader, AFloorplanTurnsWithItsPoseYawAboutItsPose) {
  // A bar along the top of a 4 x 2 m picture, and a stub below its left end; a quarter
  // turn about (1, 0) puts the bar along the left and the stub at the bottom right.
  Folder folder;
  folder.write("bar.pgm", picture({"####", "#..."}));
  WorldDiagnostics ds;
  std::string path =
      folder.write("turned.world", "resolution 1\nmodel ( bitmap \"bar.pgm\" size [4 2 1] pose [1 0 0 90] )\n");
  auto w = load_world(path, {}, ds);
  ASSERT_TRUE(w) << ds.render();
  EXPECT_DOUBLE_EQ(w->grid.origin_x(), 0);
  EXPECT_DOUBLE_EQ(w->grid.origin_y(), -2);
  EXPECT_EQ(drawing(w->grid), (std::vector<std::string>{"#.", "#.", "#.", "##"}));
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

namespace spbd::world {
namespace {

TEST(MapOf, HoldsTheStaticObjectsButNotTheMovingOnes) {
  WorldDiagnostics ds;
  auto w = load_world((std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "examples" / "worlds" /
                       "patrol.world").string(), {}, ds);
  ASSERT_TRUE(w);
  OccupancyGrid map = map_of(*w);
  EXPECT_FALSE(w->grid.occupied_at(5, 2));  // the pillar is a model, not a floorplan
  EXPECT_TRUE(map.occupied_at(5, 2));       // but a map shows it
  EXPECT_TRUE(map.occupied_at(0, 3.5));     // the crate
  EXPECT_TRUE(map.occupied_at(4, 8.5));     // the north wall
  EXPECT_FALSE(map.occupied_at(10, 7));     // the intruder moves: off the map
  EXPECT_FALSE(map.occupied_at(0, 0));
}

}  // namespace
}  // namespace spbd::world

namespace spbd::world {
namespace {

// A world of one bitmap model in a folder of its own, loaded.
std::optional<World> bitmap_world(const Folder& folder, const std::vector<std::string>& rows, const std::string& model,
                                  WorldDiagnostics& ds) {
  folder.write("shape.pgm", picture(rows));
  return load_world(folder.write("bitmap.world", "resolution 0.5\n" + model + "\n"), {}, ds);
}

TEST(LoaderBitmap, AFloorplansOriginMovesItsBodyInTheModelsFrame) {
  // A 1 x 1 m dark square; origin [1 0]: its centre 1 m ahead of the pose, turned with it.
  Folder folder;
  WorldDiagnostics ds;
  auto ahead = bitmap_world(folder, {"#"}, "model ( bitmap \"shape.pgm\" size [1 1 1] pose [2 0 0 0] origin [1 0 0 0] )", ds);
  auto turned = bitmap_world(folder, {"#"}, "model ( bitmap \"shape.pgm\" size [1 1 1] pose [2 0 0 90] origin [1 0 0 0] )", ds);
  ASSERT_TRUE(ahead && turned) << ds.render();
  EXPECT_TRUE(ahead->grid.occupied_at(3.2, 0.2));
  EXPECT_FALSE(ahead->grid.occupied_at(2.2, 0.2));
  EXPECT_TRUE(turned->grid.occupied_at(2.2, 1.2));
  EXPECT_FALSE(turned->grid.occupied_at(3.2, 0.2));
}

TEST(LoaderBitmap, TheOriginsAngleTurnsTheBodyAboutTheOrigin) {
  // A bar 2 m along x; origin [0 0 0 90] stands it along y.
  Folder folder;
  WorldDiagnostics ds;
  auto w = bitmap_world(folder, {"##"}, "model ( bitmap \"shape.pgm\" size [2 0.5 1] origin [0 0 0 90] )", ds);
  ASSERT_TRUE(w) << ds.render();
  EXPECT_TRUE(w->grid.occupied_at(0.1, 0.8));
  EXPECT_FALSE(w->grid.occupied_at(0.8, 0.1));
  // And so are the blocks of a model that is not a bitmap.
  World box = built("model ( size [2 0.5 1] origin [0 0 0 90] )\n", ds);
  ASSERT_EQ(box.objects.size(), 1u);
  for (Point2D p : box.objects[0].shapes[0]) EXPECT_NEAR(std::abs(p.x), 0.25, 1e-9);
}

TEST(LoaderBitmap, AMovingBitmapModelIsAnObjectOfItsDarkPixelsNotPartOfTheGrid) {
  // An L of three dark pixels in a 2 x 2 image, 2 x 2 m, walking east.
  Folder folder;
  WorldDiagnostics ds;
  auto w = bitmap_world(folder, {"#.", "##"},
                        "model ( name \"walker\" bitmap \"shape.pgm\" size [2 2 1] pose [0 0 0 0] fiducial_return 3 "
                        "waypoints [0 0 4 0] )\nmodel ( bitmap \"shape.pgm\" size [2 2 1] pose [10 10 0 0] )",
                        ds);
  ASSERT_TRUE(w) << ds.render();
  EXPECT_FALSE(ds.has_errors()) << ds.render();
  ASSERT_EQ(w->objects.size(), 1u);  // the static one is the floorplan
  const WorldObject& walker = w->objects[0];
  EXPECT_EQ(walker.name, "walker");
  EXPECT_EQ(walker.fiducial_return, 3);
  ASSERT_TRUE(walker.motion.has_value());
  // The left column (both rows) merged into one rectangle, and the bottom right pixel.
  // The top row's pixel (its run is not the bottom row's, so not merged), then the bottom row.
  ASSERT_EQ(walker.shapes.size(), 2u);
  expect_near(walker.shapes[0], {{-1, 0}, {0, 0}, {0, 1}, {-1, 1}}, "top left");
  expect_near(walker.shapes[1], {{-1, -1}, {1, -1}, {1, 0}, {-1, 0}}, "bottom row");
  EXPECT_FALSE(w->grid.occupied_at(-0.5, 0.5));  // not baked into the grid
  EXPECT_TRUE(w->grid.occupied_at(9.5, 10.5));   // the static one is
  EXPECT_FALSE(w->grid.occupied_at(10.5, 10.5));
  // It moves.
  Simulator sim(std::move(*w), 1);
  for (int i = 0; i < 10; ++i) sim.step();
  EXPECT_NEAR(sim.object_pose(0).x, 0.3, 1e-9);
}

TEST(LoaderBitmap, ABitmapPositionModelIsARobotAndABitmapWithAFiducialAnObject) {
  // everything.world's invader and ghost: position models with bitmaps.
  WorldDiagnostics ds;
  auto w = load_world((shared_worlds() / "everything.world").string(), {}, ds);
  ASSERT_TRUE(w) << ds.render();
  bool invader = false;
  for (const RobotSpec& r : w->robots)
    if (r.description.name == "invader") {
      invader = true;
      EXPECT_EQ(r.fiducial_return, 22);
      EXPECT_NEAR(r.description.footprint[1].y - r.description.footprint[0].y, 1.0, 1e-9);  // its size
    }
  EXPECT_TRUE(invader);
  EXPECT_EQ(ds.render().find("'bitmap'"), std::string::npos) << ds.render();
  // A static bitmap model that carries a fiducial stays an object, for finders to see.
  Folder folder;
  auto f = bitmap_world(folder, {"#"}, "model ( name \"marker\" bitmap \"shape.pgm\" size [1 1 1] fiducial_return 5 )", ds);
  ASSERT_TRUE(f) << ds.render();
  ASSERT_EQ(f->objects.size(), 1u);
  EXPECT_EQ(f->objects[0].fiducial_return, 5);
  EXPECT_EQ(f->grid.occupied_count(), 0u);
}

TEST(LoaderBitmap, FloorplanPropertiesSpbdDoesNotSimulateAreWarnedOnceWithTheirLine) {
  Folder folder;
  WorldDiagnostics ds;
  auto w = bitmap_world(folder, {"#"},
                        "define floorplan model ( gripper_return 0 )\n"
                        "floorplan ( bitmap \"shape.pgm\" size [1 1 1] map_resolution 0.02 )\n"
                        "floorplan ( bitmap \"shape.pgm\" size [1 1 1] pose [5 5 0 0] )",
                        ds);
  ASSERT_TRUE(w) << ds.render();
  std::string r = ds.render();
  EXPECT_NE(r.find("bitmap.world:2:26: warning: spbd does not simulate 'gripper_return'"), std::string::npos) << r;
  EXPECT_NE(r.find("bitmap.world:3:45: warning: spbd does not simulate 'map_resolution'"), std::string::npos) << r;
  std::string warned = "simulate 'gripper_return'";
  EXPECT_EQ(r.find(warned, r.find(warned) + 1), std::string::npos) << r;  // once for both floorplans
  EXPECT_EQ(r.find("'bitmap'"), std::string::npos) << r;
  EXPECT_EQ(r.find("'boundary'"), std::string::npos) << r;
}

// A 4 x 2 ROS map of 0.5 m cells, its lower-left corner at (1, 1): one occupied cell at
// the top left, one at the bottom right.
void write_ros_map(const Folder& folder) {
  std::string pixels = {'\0', '\xff', '\xff', '\xff', '\xff', '\xff', '\xff', '\0'};
  folder.write("m.pgm", "P5\n4 2\n255\n" + pixels);
  folder.write("m.yaml", "image: m.pgm\nresolution: 0.5\norigin: [1, 1, 0]\nnegate: 0\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
}

TEST(LoaderRosFloorplan, AMapKeepsItsOwnScaleAndOriginWithinTheModelsFrame) {
  Folder folder;
  write_ros_map(folder);
  WorldDiagnostics ds;
  auto at_rest = load_world(folder.write("a.world", "resolution 0.25\nmodel ( bitmap \"m.yaml\" )\n"), {}, ds);
  auto moved = load_world(folder.write("b.world", "resolution 0.25\nmodel ( bitmap \"m.yaml\" pose [2 0 0 90] )\n"), {}, ds);
  ASSERT_TRUE(at_rest && moved) << ds.render();
  EXPECT_FALSE(ds.has_errors()) << ds.render();
  // Where map_server puts it, each 0.5 m cell as 2 x 2 cells of the world's 0.25 m.
  EXPECT_DOUBLE_EQ(at_rest->grid.origin_x(), 1);
  EXPECT_EQ(at_rest->grid.width(), 8);
  EXPECT_EQ(at_rest->grid.occupied_count(), 8u);
  for (auto [x, y] : {std::pair{1.1, 1.9}, {1.4, 1.6}, {2.9, 1.1}, {2.6, 1.4}}) EXPECT_TRUE(at_rest->grid.occupied_at(x, y));
  EXPECT_FALSE(at_rest->grid.occupied_at(1.6, 1.9));
  // Turned a quarter about the model's pose (2, 0) and moved there: map (x, y) -> (2 - y, x).
  EXPECT_EQ(moved->grid.occupied_count(), 8u);
  EXPECT_TRUE(moved->grid.occupied_at(2 - 1.9, 1.1));   // the top-left cell
  EXPECT_TRUE(moved->grid.occupied_at(2 - 1.1, 2.9));   // the bottom-right cell
  EXPECT_FALSE(moved->grid.occupied_at(2 - 1.1, 1.1));
}

TEST(LoaderRosFloorplan, ASizeOtherThanTheMapsIsIgnoredWithAWarning) {
  Folder folder;
  write_ros_map(folder);
  WorldDiagnostics ds;
  auto same = load_world(folder.write("a.world", "model ( bitmap \"m.yaml\" size [2 1 0.5] )\n"), {}, ds);
  ASSERT_TRUE(same) << ds.render();
  EXPECT_TRUE(ds.all().empty()) << ds.render();
  auto other = load_world(folder.write("b.world", "model ( bitmap \"m.yaml\" size [20 10 0.5] )\n"), {}, ds);
  ASSERT_TRUE(other) << ds.render();
  EXPECT_NE(ds.render().find("b.world:1:25: warning: a ROS map keeps its own resolution and origin (this one is 2 x 1 m); "
                             "'size' is ignored"),
            std::string::npos)
      << ds.render();
  EXPECT_EQ(other->grid.width(), same->grid.width());
}

TEST(Loader, ThreadsIsStagesOneByDefaultBelowOneIsOneAndNotANumberAnError) {
  WorldDiagnostics none;
  EXPECT_EQ(built("resolution 0.05\n", none).threads, 1u);
  WorldDiagnostics two;
  EXPECT_EQ(built("threads 2\n", two).threads, 2u);
  EXPECT_TRUE(two.all().empty()) << two.render();  // known: no warning
  WorldDiagnostics zero;
  EXPECT_EQ(built("threads 0\n", zero).threads, 1u);
  EXPECT_EQ(zero.render(), "test.world:1:9: warning: 'threads' below 1 is 1, as in Stage\n"
                           "  threads 0\n"
                           "          ^\n");
  WorldDiagnostics many;
  EXPECT_EQ(built("threads 1000\n", many).threads, 64u);
  EXPECT_FALSE(many.has_errors());
  EXPECT_EQ(many.all().size(), 1u) << many.render();
  WorldDiagnostics half;
  EXPECT_EQ(built("threads 1.5\n", half).threads, 1u);
  EXPECT_TRUE(half.has_errors());
  WorldDiagnostics text;
  built("threads \"two\"\n", text);
  EXPECT_NE(text.render().find("test.world:1:9: error: 'threads' must be a whole number"), std::string::npos) << text.render();
}

TEST(LoaderMotion, StartAfterIsReadInSecondsAndMustNotBeNegative) {
  WorldDiagnostics ds;
  World w = built("model ( name \"intruder\" waypoints [0 0 1 0] start_after 12.5 )\n", ds);
  ASSERT_FALSE(ds.has_errors()) << ds.render();
  ASSERT_TRUE(w.objects.at(0).motion.has_value());
  EXPECT_DOUBLE_EQ(w.objects[0].motion->start_after, 12.5);
  EXPECT_TRUE(ds.all().empty()) << ds.render();  // no warning either
  WorldDiagnostics bad;
  built("model ( waypoints [0 0 1 0] start_after -1 )\n", bad);
  EXPECT_EQ(bad.render(), "test.world:1:29: error: 'start_after' is the seconds an object waits before it moves: 0 or more\n"
                          "  model ( waypoints [0 0 1 0] start_after -1 )\n"
                          "                              ^\n");
}

TEST(LoaderMotorSpeeds, AreReadInTheWorldsUnitsAndAbsentByDefault) {
  WorldDiagnostics ds;
  World w = built("position ( name \"a\" motor_speeds [0.4 0.25 45] )\nposition ( name \"b\" )\n", ds);
  ASSERT_TRUE(ds.all().empty()) << ds.render();
  ASSERT_EQ(w.robots.size(), 2u);
  ASSERT_TRUE(w.robots[0].description.motor_speeds.has_value());
  EXPECT_DOUBLE_EQ(w.robots[0].description.motor_speeds->forward, 0.4);
  EXPECT_DOUBLE_EQ(w.robots[0].description.motor_speeds->backward, 0.25);
  EXPECT_NEAR(w.robots[0].description.motor_speeds->turn, 45 * kDeg, 1e-15);
  EXPECT_FALSE(w.robots[1].description.motor_speeds.has_value());
  robot::MotorSpeeds defaults;  // those playback used before robots had their own
  EXPECT_EQ(defaults.forward, 0.3);
  EXPECT_EQ(defaults.backward, 0.2);
  EXPECT_EQ(defaults.turn, 0.5);
  // Centimetres and radians, as Stage's unit_length and unit_angle say.
  World cm = built("unit_length \"cm\"\nunit_angle \"radians\"\nposition ( motor_speeds [40 25 0.5] )\n", ds);
  EXPECT_DOUBLE_EQ(cm.robots.at(0).description.motor_speeds->forward, 0.4);
  EXPECT_DOUBLE_EQ(cm.robots.at(0).description.motor_speeds->turn, 0.5);
}

TEST(LoaderMotorSpeeds, BeyondTheVelocityBoundsIsAWarningAndNonsenseAnError) {
  WorldDiagnostics ds;
  World w = built("position ( velocity_bounds [-0.5 0.5 0 0 0 0 -90 90] motor_speeds [0.6 0.2 30] )\n", ds);
  EXPECT_FALSE(ds.has_errors()) << ds.render();
  EXPECT_NE(ds.render().find("test.world:1:54: warning: 'motor_speeds' exceeds the robot's velocity bounds (0.5 m/s and "
                             "90 degrees/s)"),
            std::string::npos)
      << ds.render();
  EXPECT_TRUE(w.robots.at(0).description.motor_speeds.has_value());  // kept: the limits hold the robot anyway
  for (const char* bad : {"[0.3 0.2]", "[0.3 0 30]", "[0.3 -0.2 30]"}) {
    WorldDiagnostics d;
    World b = built(std::string("position ( motor_speeds ") + bad + " )\n", d);
    EXPECT_EQ(d.render().find("test.world:1:12: error: 'motor_speeds' takes [forward backward turn], each above 0"), 0u)
        << d.render();
    EXPECT_FALSE(b.robots.at(0).description.motor_speeds.has_value());
  }
}

}  // namespace
}  // namespace spbd::world
