// Unit tests of the ray caster: against closed forms, and against a plain cell walk
// (no leaps) on random grids, so that a leap that skips a wall cannot go unseen.
#include "world/ray_caster.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace spbd::world {
namespace {

// The first wall cell along the ray, found cell by cell from the origin (Amanatides &
// Woo with every crossing computed from the origin, as the caster's last steps do).
double walk_every_cell(const OccupancyGrid& g, double x, double y, double dx, double dy, double max_range) {
  const double inv = 1 / g.resolution();
  double gx = (x - g.origin_x()) * inv, gy = (y - g.origin_y()) * inv, t_max = max_range * inv;
  int step_x = dx < 0 ? -1 : 1, step_y = dy < 0 ? -1 : 1;
  double inv_dx = dx != 0 ? 1 / dx : std::numeric_limits<double>::infinity();
  double inv_dy = dy != 0 ? 1 / dy : std::numeric_limits<double>::infinity();
  int cx = static_cast<int>(std::floor(gx)), cy = static_cast<int>(std::floor(gy));
  if (g.occupied(cx, cy)) return 0;
  for (int n = 0; n < 100000; ++n) {
    double tx = (cx + (step_x > 0) - gx) * inv_dx, ty = (cy + (step_y > 0) - gy) * inv_dy;
    bool along_x = tx < ty;
    double t = along_x ? tx : ty;
    if (t >= t_max) return max_range;
    along_x ? cx += step_x : cy += step_y;
    if (g.occupied(cx, cy)) {
      double at = along_x ? (cx + (step_x > 0 ? 0 : 1) - gx) / dx : (cy + (step_y > 0 ? 0 : 1) - gy) / dy;
      return at < t_max ? std::min(at * g.resolution(), max_range) : max_range;
    }
  }
  return max_range;  // left the grid long ago
}

// A 10 m x 8 m grid of 5 cm cells, its lower-left corner at (-5, -4), with `blocks`
// random rectangles of wall.
OccupancyGrid random_walls(std::mt19937& rng, int blocks) {
  OccupancyGrid g(200, 160, 0.05, -5, -4);
  std::uniform_int_distribution<int> x(0, 199), y(0, 159), size(1, 12);
  for (int b = 0; b < blocks; ++b) {
    int x0 = x(rng), y0 = y(rng), w = size(rng), h = size(rng);
    for (int j = y0; j < y0 + h; ++j)
      for (int i = x0; i < x0 + w; ++i) g.set_occupied(i, j, true);
  }
  return g;
}

TEST(RayCaster, LeapsNeverSkipAWallCellOfRandomGrids) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(-6, 6), y(-5, 5), angle(-std::numbers::pi, std::numbers::pi), range(0.1, 12);
  int hits = 0;
  for (int grid = 0; grid < 20; ++grid) {
    OccupancyGrid g = random_walls(rng, 10 + 10 * grid);
    RayCaster caster(g);
    for (int ray = 0; ray < 2000; ++ray) {
      double a = angle(rng), ox = x(rng), oy = y(rng), max_range = range(rng);
      double expected = walk_every_cell(g, ox, oy, std::cos(a), std::sin(a), max_range);
      ASSERT_EQ(caster.cast(ox, oy, std::cos(a), std::sin(a), max_range), expected)
          << "grid " << grid << " ray from (" << ox << ", " << oy << ") at " << a;
      hits += expected < max_range;
    }
  }
  EXPECT_GT(hits, 10000);  // most rays meet a wall: the walls were tested, not just free space
}

TEST(RayCaster, ManyRaysAtOnceGiveWhatEachGivesAlone) {
  std::mt19937 rng(5);
  OccupancyGrid g = random_walls(rng, 80);
  RayCaster caster(g);
  std::uniform_real_distribution<double> x(-6, 6), y(-5, 5), angle(-std::numbers::pi, std::numbers::pi);
  std::vector<RayQuery> rays;
  for (int k = 0; k < 501; ++k) {
    double a = angle(rng);
    rays.push_back({x(rng), y(rng), std::cos(a), std::sin(a), 4.0 + k % 7});
  }
  std::vector<double> ranges(rays.size(), -1);
  caster.cast(rays, ranges);
  for (size_t k = 0; k < rays.size(); ++k)
    EXPECT_EQ(ranges[k], caster.cast(rays[k].x, rays[k].y, rays[k].dx, rays[k].dy, rays[k].max_range)) << "ray " << k;
}

// Scans as the simulator casts them (a fan of rays from one origin), from random origins
// (some off the grid) on random grids, some along the axes: the vector lanes give the
// scalar walk's ranges bit for bit, four lanes at a time (AVX2) and eight (AVX-512), and
// all the plain cell walk's. (Where the CPU lacks AVX-512 or AVX2, those lanes walk the
// best way it has below them: the test then checks what it can.)
TEST(RayCaster, VectorLanesGiveTheScalarWalksRangesBitForBit) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> x(-6.5, 6.5), y(-5.5, 5.5), angle(-std::numbers::pi, std::numbers::pi),
      range(0.05, 9);
  RecordProperty("vector_lanes", wide_lanes_available()     ? "AVX-512 and AVX2"
                                 : vector_lanes_available() ? "AVX2"
                                                            : "none: scalar only");
  size_t rays_cast = 0, hits = 0;
  for (int grid = 0; grid < 12; ++grid) {
    OccupancyGrid g = random_walls(rng, 20 + 15 * grid);
    RayCaster caster(g);
    for (int scan = 0; scan < 40; ++scan) {
      double ox = x(rng), oy = y(rng), heading = angle(rng), reach = range(rng);
      std::vector<RayQuery> rays;
      for (int k = 0; k < 37 + scan; ++k) {
        double a = heading + k * std::numbers::pi / 36;
        double dx = std::cos(a), dy = std::sin(a);
        if (k % 9 == 0) dx = std::round(dx), dy = dx != 0 ? 0 : (dy < 0 ? -1 : 1);  // along an axis
        rays.push_back({ox, oy, dx, dy, k % 5 == 0 ? range(rng) : reach});
      }
      if (scan % 4 == 0) {  // diagonals from a cell's centre: every crossing a tie of x and y
        double cx = -5 + 0.05 * (20 + 4 * scan) + 0.025, cy = -4 + 0.05 * (30 + 2 * scan) + 0.025, d = std::sqrt(0.5);
        for (double sx : {-d, d})
          for (double sy : {-d, d}) rays.push_back({cx, cy, sx, sy, range(rng)});
      }
      std::vector<double> scalar(rays.size(), -1), vector(rays.size(), -2), wide(rays.size(), -3);
      caster.cast(rays, scalar, Lanes::Scalar);
      caster.cast(rays, vector, Lanes::Vector);
      caster.cast(rays, wide, Lanes::Wide);
      for (size_t k = 0; k < rays.size(); ++k) {
        const RayQuery& r = rays[k];
        ASSERT_EQ(std::bit_cast<uint64_t>(vector[k]), std::bit_cast<uint64_t>(scalar[k]))
            << "grid " << grid << " scan " << scan << " ray " << k << ": " << vector[k] << " vs " << scalar[k];
        ASSERT_EQ(std::bit_cast<uint64_t>(wide[k]), std::bit_cast<uint64_t>(scalar[k]))
            << "grid " << grid << " scan " << scan << " ray " << k << ": " << wide[k] << " vs " << scalar[k];
        ASSERT_EQ(scalar[k], walk_every_cell(g, r.x, r.y, r.dx, r.dy, r.max_range)) << "grid " << grid << " ray " << k;
        hits += scalar[k] < r.max_range;
      }
      rays_cast += rays.size();
    }
  }
  EXPECT_GT(hits, rays_cast / 3) << hits << " of " << rays_cast;  // walls were met, not only free space
}

// Fans (a robot's scans: rays from one point, some cut short, a fan of one ray, an empty
// one, some from off the grid) cast together give what cast() gives each ray alone, bit
// for bit, with any lanes.
TEST(RayCaster, FansGiveWhatEachOfTheirRaysGivesAlone) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> x(-6.5, 6.5), y(-5.5, 5.5), angle(-std::numbers::pi, std::numbers::pi),
      range(0.05, 9);
  size_t hits = 0, rays = 0;
  for (int grid = 0; grid < 8; ++grid) {
    OccupancyGrid g = random_walls(rng, 30 + 20 * grid);
    RayCaster caster(g);
    for (int robot = 0; robot < 30; ++robot) {
      const int sizes[] = {1 + robot % 50, 1, 0, 7 + robot % 3, 1};
      std::vector<std::vector<double>> dx(5), dy(5), reach(5), scalar(5), vector(5), wide(5);
      std::vector<RayFan> fans;
      std::vector<RayQuery> alone;
      for (int f = 0; f < 5; ++f) {
        double ox = x(rng), oy = y(rng), heading = angle(rng), full = range(rng);
        for (int k = 0; k < sizes[f]; ++k) {
          double a = heading + k * 0.02;
          dx[f].push_back(std::cos(a)), dy[f].push_back(std::sin(a)), reach[f].push_back(k % 4 == 0 ? range(rng) : full);
          alone.push_back({ox, oy, dx[f].back(), dy[f].back(), reach[f].back()});
        }
        scalar[f].assign(dx[f].size(), -1), vector[f].assign(dx[f].size(), -2), wide[f].assign(dx[f].size(), -3);
        fans.push_back({ox, oy, dx[f].data(), dy[f].data(), reach[f].data(), scalar[f].data(), dx[f].size()});
      }
      caster.cast(fans, Lanes::Scalar);
      for (int f = 0; f < 5; ++f) fans[f].ranges = vector[f].data();
      caster.cast(fans, Lanes::Vector);
      for (int f = 0; f < 5; ++f) fans[f].ranges = wide[f].data();
      caster.cast(fans, Lanes::Wide);
      size_t n = 0;
      for (int f = 0; f < 5; ++f)
        for (size_t k = 0; k < dx[f].size(); ++k, ++n) {
          const RayQuery& r = alone[n];
          double expected = caster.cast(r.x, r.y, r.dx, r.dy, r.max_range);
          const std::vector<std::vector<double>>* by_lanes[] = {&scalar, &vector, &wide};
          for (int lanes = 0; lanes < 3; ++lanes)  // Scalar, Vector, Wide
            ASSERT_EQ(std::bit_cast<uint64_t>((*by_lanes[lanes])[f][k]), std::bit_cast<uint64_t>(expected))
                << "fan " << f << " ray " << k << ", lanes " << lanes;
          hits += expected < r.max_range;
        }
      rays += n;
    }
  }
  EXPECT_GT(hits, rays / 4) << hits << " of " << rays;
}

TEST(RayCaster, AWallAheadIsHitWhereTheGeometrySays) {
  OccupancyGrid g(400, 400, 0.05, -10, -10);
  for (int y = 0; y < 400; ++y)
    for (int x = 300; x < 310; ++x) g.set_occupied(x, y, true);  // its face at x = 5 m
  RayCaster caster(g);
  for (double deg = -80; deg <= 80; deg += 0.37) {
    double a = deg * std::numbers::pi / 180;
    double expected = 5.0 / std::cos(a);
    double got = caster.cast(0, 0, std::cos(a), std::sin(a), 100);
    if (std::abs(std::sin(a) * expected) < 9.9) {  // the wall ends at y = +-10
      EXPECT_NEAR(got, expected, 1e-9) << deg << " degrees";
    }
  }
  EXPECT_EQ(caster.cast(0, 0, -1, 0, 8), 8);                    // away from it: nothing within 8 m
  EXPECT_EQ(caster.cast(0, 0, 1, 0, 4.99), 4.99);              // short of it
  EXPECT_EQ(caster.cast(5.2, 0, 1, 0, 8), 0);                   // from inside the wall
}

TEST(RayCaster, RaysFromOutsideTheGridEnterItOrMissIt) {
  OccupancyGrid g(100, 100, 0.1, 0, 0);  // 10 m x 10 m at the origin
  for (int y = 0; y < 100; ++y) g.set_occupied(50, y, true);  // a wall at x = 5 m
  RayCaster caster(g);
  EXPECT_NEAR(caster.cast(-3, 5.05, 1, 0, 20), 8.0, 1e-12);   // enters at x = 0, hits at 5
  EXPECT_EQ(caster.cast(-3, 5.05, -1, 0, 20), 20);            // heads away
  EXPECT_EQ(caster.cast(-3, 12, 1, 0, 20), 20);                // passes above the grid
  EXPECT_EQ(caster.cast(-3, 5.05, 1, 0, 7.5), 7.5);            // the wall is beyond its range
  EXPECT_NEAR(caster.cast(12, 5.05, -1, 0, 20), 6.9, 1e-12);  // from the other side: its face at 5.1
}

TEST(RayCaster, AGridWithoutWallsOrCellsSeesNothing) {
  OccupancyGrid open(50, 50, 0.1, 0, 0), none;
  RayCaster open_caster(open), no_caster(none);
  EXPECT_EQ(open_caster.cast(2, 2, 0.6, 0.8, 30), 30);
  EXPECT_EQ(no_caster.cast(2, 2, 0.6, 0.8, 30), 30);
  EXPECT_GT(open_caster.clearance(2, 2), 20 * 0.1);
}

TEST(RayCaster, ClearanceIsALowerBoundOfTheDistanceToTheNearestWall) {
  OccupancyGrid g(200, 200, 0.05, 0, 0);
  g.set_occupied(100, 100, true);  // one wall cell, [5, 5.05] x [5, 5.05]
  RayCaster caster(g);
  EXPECT_EQ(caster.clearance(5.02, 5.02), 0);
  for (double x : {3.0, 4.0, 4.9, 5.5, 7.2})
    for (double y : {1.0, 4.97, 6.0}) {
      double dx = std::max({5.0 - x, 0.0, x - 5.05}), dy = std::max({5.0 - y, 0.0, y - 5.05});
      double nearest = std::hypot(dx, dy);  // from (x, y) itself
      double c = caster.clearance(x, y);
      EXPECT_LE(c, nearest + 1e-12) << x << ", " << y;
      EXPECT_GE(c, nearest - 2 * 0.05 * std::numbers::sqrt2) << x << ", " << y;  // at most a cell's diagonal each way
    }
}

}  // namespace
}  // namespace spbd::world
