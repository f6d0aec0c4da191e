// Unit tests of a fan of beams against footprints: the vector lanes give the scalar
// loop's ranges bit for bit, and both what each beam alone meets.
#include "world/fan.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <numbers>
#include <random>

namespace spbd::world {
namespace {

// A box footprint (a Pioneer's, or a random one), turned by `yaw` and moved to (x, y).
std::vector<Point2D> box(double x, double y, double yaw, double half_length, double half_width) {
  std::vector<Point2D> corners = {{-half_length, -half_width}, {half_length, -half_width}, {half_length, half_width},
                                  {-half_length, half_width}};
  for (Point2D& p : corners) p = {x + std::cos(yaw) * p.x - std::sin(yaw) * p.y, y + std::sin(yaw) * p.x + std::cos(yaw) * p.y};
  return corners;
}

// A convex polygon of many vertices (more than kFaces), about (x, y).
std::vector<Point2D> disc(double x, double y, double radius, int vertices) {
  std::vector<Point2D> out;
  for (int k = 0; k < vertices; ++k) {
    double a = 2 * std::numbers::pi * k / vertices;
    out.push_back({x + radius * std::cos(a), y + radius * std::sin(a)});
  }
  return out;
}

TEST(Fan, VectorLanesGiveTheScalarLoopsHitsBitForBit) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> unit(0, 1), angle(-std::numbers::pi, std::numbers::pi);
  RecordProperty("vector_lanes", vector_lanes_available() ? "AVX2" : "none: scalar only");
  size_t hits = 0, beams_tried = 0;
  for (int scan = 0; scan < 400; ++scan) {
    size_t n = 3 + scan % 190;
    double heading = angle(rng), spread = scan % 3 == 0 ? 2 * std::numbers::pi : std::numbers::pi;
    std::vector<double> dx(n), dy(n), start(n);
    for (size_t k = 0; k < n; ++k) {
      double a = heading + spread * static_cast<double>(k) / static_cast<double>(n - 1);
      dx[k] = std::cos(a), dy[k] = std::sin(a), start[k] = k % 7 == 0 ? 0.2 + unit(rng) : 8.0;
    }
    std::vector<double> scalar = start, vector = start;
    std::vector<int32_t> scalar_robots(n, -1), vector_robots(n, -1);
    Fan a{0.1, -0.2, dx.data(), dy.data(), scalar.data(), scalar_robots.data()};
    Fan b{0.1, -0.2, dx.data(), dy.data(), vector.data(), vector_robots.data()};
    std::vector<double> alone = start;  // each beam against every footprint tried on it
    for (int robot = 0; robot < 12; ++robot) {
      double d = 0.3 + 6 * unit(rng), at = angle(rng), cx = 0.1 + d * std::cos(at), cy = -0.2 + d * std::sin(at);
      std::vector<Point2D> shape = robot % 5 == 4 ? disc(cx, cy, 0.2, 12)
                                                  : box(cx, cy, angle(rng), 0.1 + 0.2 * unit(rng), 0.1 + 0.2 * unit(rng));
      double radius = 0;
      for (Point2D p : shape) radius = std::max(radius, std::hypot(p.x - cx, p.y - cy));
      double nearest = std::hypot(cx - 0.1, cy + 0.2) - radius;
      size_t from = static_cast<size_t>(unit(rng) * static_cast<double>(n - 1)), to = n - 1 - from / 2;
      if (from > to) std::swap(from, to);
      hit_footprint(a, from, to, {cx, cy}, radius, nearest, shape, convex_orientation(shape), robot, Lanes::Scalar);
      hit_footprint(b, from, to, {cx, cy}, radius, nearest, shape, convex_orientation(shape), robot, Lanes::Vector);
      beams_tried += to - from + 1;
      for (size_t k = from; k <= to; ++k)
        if (auto t = ray_hits_polygon({0.1, -0.2}, dx[k], dy[k], shape); t && *t < alone[k]) alone[k] = *t;
    }
    for (size_t k = 0; k < n; ++k) {
      ASSERT_EQ(std::bit_cast<uint64_t>(vector[k]), std::bit_cast<uint64_t>(scalar[k])) << "scan " << scan << " beam " << k;
      ASSERT_EQ(vector_robots[k], scalar_robots[k]) << "scan " << scan << " beam " << k;
      ASSERT_NEAR(scalar[k], alone[k], 1e-9) << "scan " << scan << " beam " << k;
      hits += scalar_robots[k] >= 0;
    }
  }
  EXPECT_GT(hits, 5000u) << hits << " hits of " << beams_tried;  // footprints were hit, not only missed
}

TEST(Fan, ABeamTakesTheNearestFaceOfABoxAndOnlyANearerHit) {
  // Beams along +x from the origin; a box with its near face at x = 2.
  std::vector<double> dx = {1, 1, 1, 1, 1}, dy = {0, 0, 0, 0, 0}, best = {8, 8, 1.5, 8, 8};
  std::vector<int32_t> robots(5, -1);
  Fan fan{0, 0, dx.data(), dy.data(), best.data(), robots.data()};
  std::vector<Point2D> shape = box(2.25, 0, 0, 0.25, 0.2);
  for (Lanes lanes : {Lanes::Scalar, Lanes::Vector}) {
    std::vector<double> b = best;
    std::vector<int32_t> r = robots;
    Fan f = fan;
    f.best = b.data(), f.robots = r.data();
    hit_footprint(f, 0, 4, {2.25, 0}, std::hypot(0.25, 0.2), 2.25 - std::hypot(0.25, 0.2), shape,
                  convex_orientation(shape), 7, lanes);
    EXPECT_DOUBLE_EQ(b[0], 2.0);
    EXPECT_EQ(r[0], 7);
    EXPECT_DOUBLE_EQ(b[2], 1.5);  // something nearer already: kept
    EXPECT_EQ(r[2], -1);
  }
}

}  // namespace
}  // namespace spbd::world
