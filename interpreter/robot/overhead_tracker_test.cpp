// The overhead tracker on rendered frames: within 2 cm and 2 degrees of the true pose.
#include "spbd/robot/overhead_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "spbd/world/overhead_view.h"
#include "spbd/world/simulator.h"

namespace spbd::robot {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

world::World room_with_robots(const std::vector<Pose2D>& poses) {
  world::World w;
  w.grid = world::OccupancyGrid(200, 200, 0.05, -5, -5);
  for (int i = 0; i < 200; ++i) w.grid.set_occupied(i, 0, true), w.grid.set_occupied(0, i, true);
  for (size_t i = 0; i < poses.size(); ++i) {
    world::RobotSpec r;
    r.description = world::pioneer3dx("r" + std::to_string(i));
    r.start = poses[i];
    w.robots.push_back(r);
  }
  return w;
}

TEST(OverheadTracker, RecoversEveryRobotsPoseFromARenderedFrame) {
  std::vector<Pose2D> truth = {{0, 0, 0}, {2.33, -1.71, 37 * kDeg}, {-3.1, 2.45, -121 * kDeg}, {1.05, 3.2, 179 * kDeg}};
  world::Simulator sim(room_with_robots(truth), 1);
  world::ViewOptions opt;
  opt.pixels_per_metre = 100;
  world::OverheadView view = world::render_overhead(sim, opt);
  std::vector<TrackedMarker> seen = track_markers(view.image, view.calibration);
  ASSERT_EQ(seen.size(), truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    EXPECT_EQ(seen[i].id, static_cast<int>(i));
    EXPECT_LE(std::hypot(seen[i].pose.x - truth[i].x, seen[i].pose.y - truth[i].y), 0.02) << "robot " << i;
    double dyaw = std::remainder(seen[i].pose.yaw - truth[i].yaw, 2 * std::numbers::pi);
    EXPECT_LE(std::abs(dyaw), 2 * kDeg) << "robot " << i;
  }
}

TEST(OverheadTracker, HoldsAtEveryHeadingAndOffTheGrid) {
  std::vector<Pose2D> truth;
  for (int k = 0; k < 24; ++k)  // every 15 degrees plus a little, at positions off the pixel lattice
    truth.push_back({-3.9 + 1.51 * (k % 6) + 0.013 * k, -3.3 + 2.03 * (k / 6), (k * 15 + 3.3) * kDeg - std::numbers::pi});
  world::Simulator sim(room_with_robots(truth), 1);
  world::ViewOptions opt;
  opt.pixels_per_metre = 100;
  opt.labels = false;
  world::OverheadView view = world::render_overhead(sim, opt);
  std::vector<TrackedMarker> seen = track_markers(view.image, view.calibration);
  ASSERT_EQ(seen.size(), truth.size());
  double worst_d = 0, worst_a = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    worst_d = std::max(worst_d, std::hypot(seen[i].pose.x - truth[i].x, seen[i].pose.y - truth[i].y));
    worst_a = std::max(worst_a, std::abs(std::remainder(seen[i].pose.yaw - truth[i].yaw, 2 * std::numbers::pi)));
  }
  EXPECT_LE(worst_d, 0.02);
  EXPECT_LE(worst_a, 2 * kDeg);
  RecordProperty("worst_cm", std::to_string(worst_d * 100));
  RecordProperty("worst_deg", std::to_string(worst_a / kDeg));
}

TEST(OverheadTracker, AnEmptyOrMalformedImageHasNoMarkers) {
  EXPECT_TRUE(track_markers({}, {}).empty());
  CameraImage bad{10, 10, std::vector<uint8_t>(12)};
  EXPECT_TRUE(track_markers(bad, {}).empty());
}

TEST(OverheadView, SavesAPngOrSaysWhyNot) {
  world::Simulator sim(room_with_robots({{0, 0, 0}}), 1);
  world::OverheadView view = world::render_overhead(sim, {});
  EXPECT_EQ(view.image.width, 500);  // 10 m at 50 px/m
  EXPECT_NE(world::save_png(view.image, "/nonexistent-folder/x.png"), "");
}

}  // namespace
}  // namespace spbd::robot
